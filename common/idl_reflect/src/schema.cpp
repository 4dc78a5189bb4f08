#include "vigor/idl_reflect/schema.hpp"

namespace vigor::idl_reflect {

size_t size_of(Primitive p) {
  switch (p) {
    case Primitive::kBoolean:
    case Primitive::kOctet:
    case Primitive::kChar:
    case Primitive::kInt8:
    case Primitive::kUint8:
      return 1;
    case Primitive::kInt16:
    case Primitive::kUint16:
      return 2;
    case Primitive::kInt32:
    case Primitive::kUint32:
    case Primitive::kFloat32:
      return 4;
    case Primitive::kInt64:
    case Primitive::kUint64:
    case Primitive::kFloat64:
      return 8;
  }
  return 1;
}

std::string_view idl_name(Primitive p) {
  switch (p) {
    case Primitive::kBoolean:
      return "boolean";
    case Primitive::kOctet:
      return "octet";
    case Primitive::kChar:
      return "char";
    case Primitive::kInt8:
      return "int8";
    case Primitive::kUint8:
      return "uint8";
    case Primitive::kInt16:
      return "short";
    case Primitive::kUint16:
      return "unsigned short";
    case Primitive::kInt32:
      return "long";
    case Primitive::kUint32:
      return "unsigned long";
    case Primitive::kInt64:
      return "long long";
    case Primitive::kUint64:
      return "unsigned long long";
    case Primitive::kFloat32:
      return "float";
    case Primitive::kFloat64:
      return "double";
  }
  return "?";
}

std::string Type::describe() const {
  switch (kind) {
    case Kind::kPrimitive:
      return std::string(idl_name(primitive));
    case Kind::kString:
      return bound ? "string<" + std::to_string(bound) + ">" : "string";
    case Kind::kSequence:
      return "sequence<" + element->describe() +
             (bound ? ", " + std::to_string(bound) : std::string()) + ">";
    case Kind::kArray: {
      std::string dims;
      const Type* t = this;
      // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
      for (; t->kind == Kind::kArray; t = t->element) {
        dims += '[';
        dims += std::to_string(t->bound);
        dims += ']';
      }
      return t->describe() + dims;
    }
    case Kind::kStruct:
    case Kind::kEnum:
      return name;
  }
  return "?";
}

Schema::Schema() = default;
Schema::~Schema() = default;
Schema::Schema(Schema&&) noexcept = default;
Schema& Schema::operator=(Schema&&) noexcept = default;

namespace {
std::string_view strip_root(std::string_view name) {
  if (name.substr(0, 2) == "::") name.remove_prefix(2);
  return name;
}
}  // namespace

const Type* Schema::find(std::string_view scoped_name) const {
  auto it = named_.find(strip_root(scoped_name));
  return it == named_.end() ? nullptr : it->second;
}

const Type& Schema::at(std::string_view scoped_name) const {
  if (const Type* t = find(scoped_name)) return *t;
  std::string known;
  for (const auto& s : struct_order_) known += (known.empty() ? "" : ", ") + s;
  throw std::out_of_range("type '" + std::string(scoped_name) +
                          "' is not in the schema (structs: " + (known.empty() ? "none" : known) +
                          ")");
}

std::optional<ConstValue> Schema::constant(std::string_view scoped_name) const {
  auto it = constants_.find(strip_root(scoped_name));
  if (it == constants_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> Schema::struct_names() const { return struct_order_; }

const Type* Schema::add(Type type) {
  types_.push_back(std::make_unique<Type>(std::move(type)));
  return types_.back().get();
}

void Schema::name(const std::string& scoped_name, const Type* type) {
  named_[scoped_name] = type;
  if (type->kind == Type::Kind::kStruct && type->name == scoped_name) {
    struct_order_.push_back(scoped_name);
  }
}

void Schema::set_constant(const std::string& scoped_name, ConstValue value) {
  constants_[scoped_name] = std::move(value);
}

}  // namespace vigor::idl_reflect
