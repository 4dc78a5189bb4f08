#include "vigor/topic_tool/sample_formatter.hpp"

#include <vigor_msgs/idl_schemas.hpp>

namespace vigor::topic_tool {

const std::string& embedded_schema(const std::string& type_name) {
  const auto& schemas = vigor::msg::idl_schemas();
  if (auto it = schemas.find(type_name); it != schemas.end()) return it->second;
  std::string known;
  for (const auto& [name, text] : schemas) known += (known.empty() ? "" : ", ") + name;
  throw std::runtime_error("no IDL schema for type '" + type_name + "' (built-in: " + known +
                           "); give its IDL with --idl FILE");
}

SampleFormatter::SampleFormatter(const std::string& type_name, FormatOptions options,
                                 const std::string& idl_text, const std::string& idl_origin)
    : options_(std::move(options)) {
  if (idl_text.empty()) {
    schema_ = idl_reflect::Schema::parse(embedded_schema(type_name), type_name + " (built-in IDL)");
  } else {
    schema_ = idl_reflect::Schema::parse(idl_text, idl_origin.empty() ? "<idl>" : idl_origin);
  }
  type_ = schema_.find(type_name);
  if (!type_ || type_->kind != idl_reflect::Type::Kind::kStruct) {
    std::string known;
    for (const auto& s : schema_.struct_names()) known += (known.empty() ? "" : ", ") + s;
    throw std::runtime_error("the IDL defines no struct '" + type_name +
                             "' (structs: " + (known.empty() ? "none" : known) + ")");
  }
  if (!options_.field.empty()) path_ = idl_reflect::FieldPath::compile(*type_, options_.field);
}

std::string SampleFormatter::format(std::span<const uint8_t> payload, int64_t source_stamp_ns,
                                    int64_t reception_stamp_ns) const {
  idl_reflect::DecodeOptions decode;
  decode.full = options_.full;
  idl_reflect::Json value =
      path_ ? idl_reflect::extract(*path_, payload, decode) : idl_reflect::decode(*type_, payload, decode);
  if (options_.with_info) {
    value = idl_reflect::Json{{"source_stamp_ns", source_stamp_ns},
                          {"reception_stamp_ns", reception_stamp_ns},
                          {"value", std::move(value)}};
  }
  // Strings are bytes on the wire: invalid UTF-8 becomes U+FFFD instead of an exception.
  return value.dump(-1, ' ', false, idl_reflect::Json::error_handler_t::replace);
}

}  // namespace vigor::topic_tool
