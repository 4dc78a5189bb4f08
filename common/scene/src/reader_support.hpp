#pragma once
// What the model readers (OBJ, .cao, STL) share: errors naming the file and line, tokens and
// numbers of a text line, and the naming and summary of a finished model.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include <vigor/scene/model.hpp>

namespace vigor::scene::detail {

class LineError {
 public:
  LineError(const std::string& path, int line)
      : prefix_(path + ":" + std::to_string(line) + ": ") {}
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(prefix_ + what);
  }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string prefix_;
};

inline std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    const size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
    if (i > start) tokens.push_back(text.substr(start, i - start));
  }
  return tokens;
}

inline double parse_number(std::string_view token, const LineError& error) {
  double value = 0;
  const char* end = token.data() + token.size();
  // from_chars refuses a leading '+', which some exporters write.
  const char* begin = token.data() + (token.size() > 1 && token[0] == '+' ? 1 : 0);
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end)
    error.fail("expected a number, got '" + std::string(token) + "'");
  if (!std::isfinite(value)) error.fail("number is NaN or infinite: '" + std::string(token) + "'");
  return value;
}

// The file name without directory and extension.
inline std::string file_stem(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const std::string name = path.substr(slash == std::string::npos ? 0 : slash + 1);
  return name.substr(0, name.find_last_of('.'));
}

// Names the model (`name`, or the file's stem) and logs what it is made of.
void finish_model(Model& model, const std::string& path, const std::string& name);

}  // namespace vigor::scene::detail
