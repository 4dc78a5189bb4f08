#pragma once
// Turns a serialized sample of a type known only by name into one line of compact JSON, using
// the type's IDL (embedded vigor_msgs schemas, or a file given by the user).
#include <optional>
#include <span>
#include <string>

#include "vigor/idl_reflect/field_path.hpp"

namespace vigor::topic_tool {

struct FormatOptions {
  std::string field;       // a field path ("header.stamp_ns"); empty: the whole sample
  bool full = false;       // long octet arrays in full instead of summarised
  bool with_info = false;  // wrap as {"source_stamp_ns", "reception_stamp_ns", "value"}
};

class SampleFormatter {
 public:
  // `idl_text` empty: the schema comes from vigor::msg::idl_schemas(). Throws std::runtime_error
  // if the type has no schema, idl_reflect::IdlError / PathError for a bad IDL text or field path.
  SampleFormatter(const std::string& type_name, FormatOptions options,
                  const std::string& idl_text = "", const std::string& idl_origin = "");

  // One line, no newline. Throws idl_reflect::DecodeError for a payload that does not fit the type.
  std::string format(std::span<const uint8_t> payload, int64_t source_stamp_ns = 0,
                     int64_t reception_stamp_ns = 0) const;

  const idl_reflect::Type& type() const { return *type_; }

 private:
  FormatOptions options_;
  idl_reflect::Schema schema_;
  const idl_reflect::Type* type_ = nullptr;
  std::optional<idl_reflect::FieldPath> path_;
};

// The IDL text of `type_name` among the embedded schemas; throws std::runtime_error listing them.
const std::string& embedded_schema(const std::string& type_name);

}  // namespace vigor::topic_tool
