#pragma once
// A component's parameters, each declared once with default, description and allowed range,
// then filled from a YAML file and `--set key=value` overrides. Every error names the file, the
// line and the key, and says what was expected. Unknown keys are errors.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace vigor::runtime {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Range {
  std::optional<double> min;
  std::optional<double> max;
};

class Parameters {
 public:
  explicit Parameters(std::string owner);

  // Declare a parameter bound to `target`, which receives `default_value` at once.
  // Keys may be dotted ("link.port") and then live in nested YAML maps.
  void declare(const std::string& key, double& target, double default_value,
               std::string description, Range range = {});
  void declare(const std::string& key, int& target, int default_value, std::string description,
               Range range = {});
  void declare(const std::string& key, bool& target, bool default_value,
               std::string description);
  void declare(const std::string& key, std::string& target, std::string default_value,
               std::string description, std::vector<std::string> allowed = {});
  // A fixed-size list when `size` > 0, otherwise any length.
  void declare(const std::string& key, std::vector<double>& target,
               std::vector<double> default_value, std::string description, size_t size = 0,
               Range range = {});

  // Reads a YAML map; throws ConfigError "<file>:<line>: <key>: ..." on the first problem.
  void load_file(const std::string& path);
  // Same for a YAML text (tests, embedded defaults); `origin` names it in errors.
  void load_string(const std::string& yaml_text, const std::string& origin);
  // `key=value`, the value parsed as YAML ("--set link.port=5000").
  void set_override(const std::string& assignment);

  // The declared parameters as a commented YAML file: the documented defaults.
  std::string defaults_as_yaml() const;
  // Current values as one line per key, for the start-up log.
  std::string summary() const;

  const std::string& owner() const { return owner_; }

 private:
  struct Entry;
  Entry& add(const std::string& key, std::string description);
  Entry* find(const std::string& key);
  void apply(const std::string& key, const void* yaml_node, const std::string& where);

  std::string owner_;
  std::vector<Entry> entries_;

 public:
  ~Parameters();
  Parameters(Parameters&&) noexcept;
  Parameters& operator=(Parameters&&) noexcept;
};

}  // namespace vigor::runtime
