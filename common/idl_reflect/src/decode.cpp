#include "vigor/idl_reflect/decode.hpp"

#include "cdr_walker.hpp"

namespace vigor::idl_reflect {

Json decode(const Type& type, std::span<const uint8_t> payload, const DecodeOptions& options) {
  detail::CdrWalker walker(payload, options, type.describe());
  Json out;
  walker.value(type, &out);
  return out;
}

Json decode(const Schema& schema, std::string_view type_name, std::span<const uint8_t> payload,
            const DecodeOptions& options) {
  return decode(schema.at(type_name), payload, options);
}

}  // namespace vigor::idl_reflect
