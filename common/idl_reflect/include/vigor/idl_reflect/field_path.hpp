#pragma once
// A field of a message by its path ("header.stamp_ns", "translation[2]", "points[1].u",
// "k[0]"), checked once against the type and then read from each payload without decoding the
// rest of it (the fields before it are skipped, fixed-size arrays in O(1)): for plots and
// `vigor topic echo --field`.
#include <optional>
#include <string>
#include <vector>

#include "vigor/idl_reflect/decode.hpp"

namespace vigor::idl_reflect {

// A path that does not fit the type: names the path, the segment and what the type offers.
class PathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FieldPath {
 public:
  struct Step {
    bool is_index = false;
    size_t member = 0;   // !is_index: index into Type::members
    uint32_t index = 0;  // is_index: element of an array or a sequence
  };

  // Throws PathError. An empty path is the whole message. `root` must outlive the path.
  static FieldPath compile(const Type& root, std::string_view path);

  const std::string& text() const { return text_; }
  const Type& root() const { return *root_; }
  const Type& leaf() const { return *leaf_; }
  const std::vector<Step>& steps() const { return steps_; }

 private:
  std::string text_;
  const Type* root_ = nullptr;
  const Type* leaf_ = nullptr;
  std::vector<Step> steps_;
};

// The field's value in `payload`; null if the path indexes past the end of a sequence in this
// sample. Throws DecodeError as decode() does.
Json extract(const FieldPath& path, std::span<const uint8_t> payload,
             const DecodeOptions& options = {});
// A numeric field (integer, float, boolean as 0/1, enum as its value) as a double; nullopt if
// absent in this sample or not a number (a string, a struct).
std::optional<double> extract_number(const FieldPath& path, std::span<const uint8_t> payload);

}  // namespace vigor::idl_reflect
