#pragma once
// The preprocessed IDL text (no directives: `cpp -P` output) that defines each VIGOR-DDS type,
// keyed by the fully scoped type name ("vigor::msg::Image"). Used as MCAP `omgidl` schemas.
#include <map>
#include <string>

namespace vigor::msg {
const std::map<std::string, std::string>& idl_schemas();
}  // namespace vigor::msg
