#pragma once
// Walks a classic-CDR payload along a Type: decodes into JSON, or skips (no output), or follows
// a field path. Every read is bounds-checked; errors name the field being read.
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "vigor/idl_reflect/decode.hpp"
#include "vigor/idl_reflect/field_path.hpp"

namespace vigor::idl_reflect::detail {

class CdrWalker {
 public:
  static constexpr size_t kHeaderBytes = 4;

  // Checks the encapsulation header; `root_name` names the message in errors.
  CdrWalker(std::span<const uint8_t> payload, const DecodeOptions& options, std::string root_name);

  // Decodes a value of `type` at the current position into `out`, or skips it if out is null.
  void value(const Type& type, Json* out);
  // Follows steps[i..] from a value of `type` at the current position; null if absent.
  Json follow(const Type& type, const std::vector<FieldPath::Step>& steps, size_t i);

 private:
  struct Crumb {
    const std::string* member = nullptr;  // else an index
    uint64_t index = 0;
  };

  void align(size_t n);
  void need(size_t n, const char* what);
  template <class T>
  T read_raw();
  Json read_primitive(Primitive p);
  uint32_t read_length(const char* what);
  void elements(const Type& element, uint64_t count, Json* out);
  void check_count(const Type& element, uint64_t count);
  void skip_elements(const Type& element, uint64_t count);
  [[noreturn]] void fail(const std::string& what) const;
  std::string path() const;

  std::span<const uint8_t> payload_;
  const DecodeOptions& options_;
  std::string root_name_;
  size_t pos_ = kHeaderBytes;
  bool swap_ = false;
  std::vector<Crumb> crumbs_;
};

// Smallest number of bytes a value of `type` occupies (alignment ignored), saturating: bounds a
// sequence count against the bytes left.
size_t min_size(const Type& type);

}  // namespace vigor::idl_reflect::detail
