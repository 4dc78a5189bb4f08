#pragma once
// The types of an IDL text, known at run time: what a generic tool (topic echo, recorder, plot)
// needs to decode a CDR payload of a type it was not compiled against.
//
// Supported subset (what `cpp -P` leaves of our idl/ files, plus a little more): modules, structs
// (with single inheritance), enums (with @value), consts (integer expressions, float, string,
// char and boolean literals), typedefs, the primitive types (boolean, octet, char, short, long,
// long long, their unsigned forms, int8..uint64, float, double), bounded and unbounded strings,
// sequence<T[, N]>, fixed arrays T name[N][M]..., annotations (skipped, except @value).
// Not supported (an error naming the line): unions, wchar/wstring, long double, fixed, any,
// bitsets, bitmasks, maps, interfaces.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vigor::idl_reflect {

// A malformed or unsupported IDL text: "<origin>:<line>:<column>: <what was expected>".
class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Primitive : uint8_t {
  kBoolean,
  kOctet,
  kChar,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64,
};

// Size (and, in classic CDR, alignment) of a primitive in bytes.
size_t size_of(Primitive p);
// The IDL spelling ("unsigned long long").
std::string_view idl_name(Primitive p);

struct Type;

struct Member {
  std::string name;
  const Type* type = nullptr;
};

struct Enumerator {
  std::string name;
  uint32_t value = 0;  // CDR carries an enum as an unsigned 32-bit integer
};

struct Type {
  enum class Kind { kPrimitive, kString, kSequence, kArray, kStruct, kEnum };

  Kind kind = Kind::kPrimitive;
  Primitive primitive = Primitive::kOctet;  // kPrimitive
  uint32_t bound = 0;                       // kString, kSequence: 0 = unbounded; kArray: length
  const Type* element = nullptr;            // kSequence, kArray (a multi-dim array nests arrays)
  std::string name;                         // kStruct, kEnum: fully scoped ("vigor::msg::Header")
  const Type* base = nullptr;               // kStruct: the inherited struct, if any
  std::vector<Member> members;              // kStruct: the base's members first, as serialized
  std::vector<Enumerator> enumerators;      // kEnum
  int line = 0;                             // kStruct, kEnum: where it is defined

  bool is_octet_like() const {
    return kind == Kind::kPrimitive &&
           (primitive == Primitive::kOctet || primitive == Primitive::kUint8 ||
            primitive == Primitive::kInt8);
  }
  bool is_char() const { return kind == Kind::kPrimitive && primitive == Primitive::kChar; }
  // "sequence<double, 14>", "vigor::msg::Header", "double[9]": for messages and `--help`.
  std::string describe() const;
};

using ConstValue = std::variant<int64_t, double, std::string, bool>;

// The parsed types of one self-contained IDL text. Types live as long as the Schema; a Schema can
// be moved but not copied (types point at each other).
class Schema {
 public:
  // Throws IdlError naming `origin`, the line and the column of the first problem.
  static Schema parse(std::string_view idl_text, const std::string& origin = "<idl>");

  Schema();
  ~Schema();
  Schema(Schema&&) noexcept;
  Schema& operator=(Schema&&) noexcept;
  Schema(const Schema&) = delete;
  Schema& operator=(const Schema&) = delete;

  // A struct, enum or typedef by its fully scoped name ("vigor::msg::Image"; a leading "::" is
  // allowed); nullptr if unknown.
  const Type* find(std::string_view scoped_name) const;
  // As find(), but throws std::out_of_range listing the structs the schema defines.
  const Type& at(std::string_view scoped_name) const;
  std::optional<ConstValue> constant(std::string_view scoped_name) const;
  // Fully scoped names of every struct, in definition order.
  std::vector<std::string> struct_names() const;

  // Used by the parser.
  const Type* add(Type type);
  void name(const std::string& scoped_name, const Type* type);
  void set_constant(const std::string& scoped_name, ConstValue value);

 private:
  std::vector<std::unique_ptr<Type>> types_;
  std::map<std::string, const Type*, std::less<>> named_;
  std::vector<std::string> struct_order_;
  std::map<std::string, ConstValue, std::less<>> constants_;
};

}  // namespace vigor::idl_reflect
