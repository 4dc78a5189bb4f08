#include "vigor/idl_reflect/field_path.hpp"

#include <cctype>

#include "cdr_walker.hpp"

namespace vigor::idl_reflect {

namespace {

std::string member_list(const Type& t) {
  std::string names;
  for (const auto& m : t.members) names += (names.empty() ? "" : ", ") + m.name;
  return names.empty() ? "none" : names;
}

}  // namespace

FieldPath FieldPath::compile(const Type& root, std::string_view path) {
  FieldPath fp;
  fp.text_ = std::string(path);
  fp.root_ = &root;
  const Type* type = &root;
  size_t i = 0;
  auto fail = [&](const std::string& what) -> void {
    throw PathError("field path '" + fp.text_ + "' (at character " + std::to_string(i + 1) +
                    "): " + what);
  };
  bool expect_name = !path.empty();
  while (i < path.size() || expect_name) {
    if (expect_name) {
      const size_t start = i;
      while (i < path.size() &&
             (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_')) {
        ++i;
      }
      const std::string name(path.substr(start, i - start));
      if (name.empty()) {
        i = start;
        fail("expected a field name");
      }
      if (type->kind != Type::Kind::kStruct) {
        i = start;
        fail("'" + name + "' is not a field: " + type->describe() + " has no fields");
      }
      size_t member = type->members.size();
      for (size_t m = 0; m < type->members.size(); ++m) {
        if (type->members[m].name == name) member = m;
      }
      if (member == type->members.size()) {
        i = start;
        fail("no field '" + name + "' in " + type->name + " (fields: " + member_list(*type) + ")");
      }
      fp.steps_.push_back(Step{false, member, 0});
      type = type->members[member].type;
      expect_name = false;
    } else if (path[i] == '[') {
      const size_t start = ++i;
      while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i]))) ++i;
      if (i == start || i >= path.size() || path[i] != ']') fail("expected an index like [2]");
      const std::string digits(path.substr(start, i - start));
      ++i;
      if (type->kind != Type::Kind::kArray && type->kind != Type::Kind::kSequence) {
        fail(type->describe() + " is not an array or a sequence");
      }
      const unsigned long long index = std::stoull(digits);
      if (type->kind == Type::Kind::kArray && index >= type->bound) {
        fail("index " + digits + " is out of " + type->describe());
      }
      if (type->kind == Type::Kind::kSequence && type->bound && index >= type->bound) {
        fail("index " + digits + " is beyond the bound of " + type->describe());
      }
      if (index > 0xffffffffULL) fail("index " + digits + " is too large");
      fp.steps_.push_back(Step{true, 0, static_cast<uint32_t>(index)});
      type = type->element;
    } else if (path[i] == '.') {
      ++i;
      expect_name = true;
    } else {
      fail(std::string("unexpected '") + path[i] + "'");
    }
  }
  fp.leaf_ = type;
  return fp;
}

Json extract(const FieldPath& path, std::span<const uint8_t> payload,
             const DecodeOptions& options) {
  detail::CdrWalker walker(payload, options, path.root().describe());
  return walker.follow(path.root(), path.steps(), 0);
}

std::optional<double> extract_number(const FieldPath& path, std::span<const uint8_t> payload) {
  DecodeOptions options;
  options.enum_names = false;
  const Json v = extract(path, payload, options);
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

}  // namespace vigor::idl_reflect
