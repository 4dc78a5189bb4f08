// The IDL subset beyond our own files (typedefs, multi-dim arrays, inheritance, nested sequences,
// constant expressions, @value, scoped names), checked against payloads written by Fast CDR
// itself; and parse errors that name the line.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <random>

#include "vigor/idl_reflect/decode.hpp"
#include "vigor/idl_reflect/field_path.hpp"

using namespace vigor::idl_reflect;

namespace {

constexpr const char* kIdl = R"(
// A comment, and a stray preprocessor line as cpp may leave one.
#pragma once
module outer {
  const long N = 2 * (1 + 2);          /* 6 */
  const unsigned long SHIFTED = 1 << 4;
  const double HALF = 1.0 / 2;
  const string GREETING = "hi";
  typedef double Vec3[3];
  typedef sequence<long, N> Longs;
  module inner {
    enum Color { RED, @value(5) GREEN, BLUE };
    @final struct Base { char c; };
    struct Derived : Base {
      double d;
      short s;
      long long ll;
      Vec3 v;
      short grid[2][3];
      Longs longs;
      sequence<sequence<octet>> nested;
      Color color;
      boolean flag;
      float f;
      uint8 u8;
      @key string<N> name;
      unsigned short us, us2;
      ::outer::inner::Base b2;
      int8 i8;
      unsigned long long ull;
    };
  };
};
)";

std::vector<uint8_t> derived_payload(eprosima::fastcdr::Cdr::Endianness endianness) {
  std::vector<uint8_t> buffer(1024);
  eprosima::fastcdr::FastBuffer fast(reinterpret_cast<char*>(buffer.data()), buffer.size());
  eprosima::fastcdr::Cdr ser(fast, endianness, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  ser << 'a';                                     // Base::c
  ser << 1.5;                                     // d (aligned to 8)
  ser << static_cast<int16_t>(-7);                // s
  ser << static_cast<int64_t>(-1234567890123LL);  // ll
  const double v[3] = {0.25, -0.5, 4.0};
  ser.serializeArray(v, 3);
  const int16_t grid[6] = {1, 2, 3, 4, 5, 6};
  ser.serializeArray(grid, 6);
  ser << std::vector<int32_t>{10, -20, 30};
  ser << std::vector<std::vector<uint8_t>>{{1, 2, 3}, {}, {255}};
  ser << static_cast<uint32_t>(6);  // BLUE
  ser << true;
  ser << 2.5f;
  ser << static_cast<uint8_t>(200);
  ser << std::string("abcdef");
  ser << static_cast<uint16_t>(65535);
  ser << static_cast<uint16_t>(1);
  ser << 'z';  // b2.c
  ser << static_cast<int8_t>(-3);
  ser << static_cast<uint64_t>(18446744073709551615ULL);
  buffer.resize(ser.getSerializedDataLength());
  return buffer;
}

const Json kExpected = Json::parse(R"({
  "c": "a", "d": 1.5, "s": -7, "ll": -1234567890123, "v": [0.25, -0.5, 4.0],
  "grid": [[1, 2, 3], [4, 5, 6]], "longs": [10, -20, 30], "nested": [[1, 2, 3], [], [255]],
  "color": "BLUE", "flag": true, "f": 2.5, "u8": 200, "name": "abcdef", "us": 65535, "us2": 1,
  "b2": {"c": "z"}, "i8": -3, "ull": 18446744073709551615
})");

std::string parse_error(const std::string& idl) {
  try {
    Schema::parse(idl, "test.idl");
  } catch (const IdlError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(IdlSubset, ParsesTypesAndConstants) {
  const Schema schema = Schema::parse(kIdl, "subset.idl");
  EXPECT_EQ(std::get<int64_t>(*schema.constant("outer::N")), 6);
  EXPECT_EQ(std::get<int64_t>(*schema.constant("::outer::SHIFTED")), 16);
  EXPECT_EQ(std::get<double>(*schema.constant("outer::HALF")), 0.5);
  EXPECT_EQ(std::get<std::string>(*schema.constant("outer::GREETING")), "hi");
  EXPECT_EQ(std::get<int64_t>(*schema.constant("outer::inner::BLUE")), 6);

  const Type& derived = schema.at("outer::inner::Derived");
  ASSERT_NE(derived.base, nullptr);
  EXPECT_EQ(derived.base->name, "outer::inner::Base");
  EXPECT_EQ(derived.members.front().name, "c");
  EXPECT_EQ(derived.members.size(), 18u);
  EXPECT_EQ(schema.struct_names(),
            (std::vector<std::string>{"outer::inner::Base", "outer::inner::Derived"}));
  const Type& color = schema.at("outer::inner::Color");
  ASSERT_EQ(color.enumerators.size(), 3u);
  EXPECT_EQ(color.enumerators[1].value, 5u);
  EXPECT_EQ(color.enumerators[2].value, 6u);
  EXPECT_EQ(schema.at("outer::Longs").describe(), "sequence<long, 6>");
  EXPECT_EQ(derived.members[5].type->describe(), "short[2][3]");
  EXPECT_THROW(schema.at("outer::Nope"), std::out_of_range);
}

TEST(IdlSubset, DecodesWhatFastCdrWritesInBothByteOrders) {
  const Schema schema = Schema::parse(kIdl, "subset.idl");
  for (auto endianness :
       {eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::BIG_ENDIANNESS}) {
    const auto payload = derived_payload(endianness);
    const Json got = decode(schema, "outer::inner::Derived", payload);
    EXPECT_EQ(got, kExpected) << got.dump();
  }
}

TEST(IdlSubset, FieldPathsReachNestedValues) {
  const Schema schema = Schema::parse(kIdl, "subset.idl");
  const Type& derived = schema.at("outer::inner::Derived");
  const auto payload = derived_payload(eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  auto at = [&](const char* path) { return extract(FieldPath::compile(derived, path), payload); };
  EXPECT_EQ(at("grid[1][2]"), 6);
  EXPECT_EQ(at("grid[1]"), Json::parse("[4, 5, 6]"));
  EXPECT_EQ(at("nested[2][0]"), 255);
  EXPECT_EQ(at("nested[1][0]"), nullptr);  // that inner sequence is empty
  EXPECT_EQ(at("nested[5]"), nullptr);
  EXPECT_EQ(at("b2.c"), "z");
  EXPECT_EQ(at("ull"), 18446744073709551615ULL);
  EXPECT_EQ(at(""), kExpected);
  EXPECT_EQ(*extract_number(FieldPath::compile(derived, "color"), payload), 6.0);
  EXPECT_EQ(*extract_number(FieldPath::compile(derived, "flag"), payload), 1.0);
  EXPECT_FALSE(extract_number(FieldPath::compile(derived, "name"), payload));
  EXPECT_EQ(FieldPath::compile(derived, "grid[0]").leaf().describe(), "short[3]");
}

TEST(IdlSubset, BadFieldPathsAreExplained) {
  const Schema schema = Schema::parse(kIdl, "subset.idl");
  const Type& derived = schema.at("outer::inner::Derived");
  auto error = [&](const char* path) -> std::string {
    try {
      FieldPath::compile(derived, path);
    } catch (const PathError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error("nope").find("no field 'nope' in outer::inner::Derived (fields: c, d,"),
            std::string::npos);
  EXPECT_NE(error("v[3]").find("index 3 is out of double[3]"), std::string::npos);
  EXPECT_NE(error("longs[6]").find("beyond the bound"), std::string::npos);
  EXPECT_NE(error("d[0]").find("double is not an array"), std::string::npos);
  EXPECT_NE(error("b2.c.x").find("char has no fields"), std::string::npos);
  EXPECT_NE(error("grid[").find("expected an index"), std::string::npos);
  EXPECT_NE(error("b2.").find("expected a field name"), std::string::npos);
}

TEST(IdlErrors, NameTheLineAndWhatWasExpected) {
  EXPECT_EQ(parse_error("module m {\nstruct A {\n  long x\n};\n};"),
            "test.idl:4:1: expected ';' after member 'x' of struct 'm::A', found '}'");
  EXPECT_EQ(parse_error("struct A {\n  Foo x;\n};"), "test.idl:2:3: unknown type 'Foo'");
  EXPECT_EQ(parse_error("module m {\n  union U switch (long) { case 1: long a; };\n};"),
            "test.idl:2:3: 'union' is not supported (supported: module, struct, enum, const, "
            "typedef)");
  EXPECT_EQ(parse_error("struct A { long x; double x; };"),
            "test.idl:1:27: member 'x' is declared twice in struct 'A'");
  EXPECT_EQ(parse_error("struct A {\n string<0> s; };"),
            "test.idl:2:9: string bound must be between 1 and 4294967295, got 0");
  EXPECT_EQ(parse_error("struct A { long double x; };"),
            "test.idl:1:12: 'long double' is not supported");
  EXPECT_EQ(parse_error("struct A { long x; };\nstruct A { long y; };"),
            "test.idl:2:8: 'A' is already defined at line 1");
  EXPECT_EQ(parse_error("/* open\n\n"), "test.idl:1:1: unterminated comment");
  EXPECT_EQ(parse_error("struct A { long x[M]; };"), "test.idl:1:19: unknown constant 'M'");
  EXPECT_EQ(parse_error("struct A { @optional long x; };"),
            "test.idl:1:12: annotation @optional changes the CDR layout and is not supported");
  EXPECT_EQ(parse_error("module m {\n  struct A { long x; };\n"),
            "test.idl:3:1: expected '}' closing module 'm', found end of input");
  EXPECT_EQ(parse_error("struct A { wstring w; };"),
            "test.idl:1:12: type 'wstring' is not supported");
  EXPECT_EQ(parse_error("const long X = 1 / 0;"), "test.idl:1:18: division by zero");
  EXPECT_EQ(parse_error("struct A { long x; } $"), "test.idl:1:22: unexpected character '$'");
}

TEST(IdlErrors, MangledTextIsAnErrorOrAValidSchemaNeverACrash) {
  std::mt19937 rng(11);
  const std::string original = kIdl;
  const std::string alphabet = "{}[]<>();,:=@ \nabcxyz019_\"'/*-";
  int parsed = 0, refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text = original;
    for (int k = 0; k < 3; ++k) {
      const size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0:
          text.erase(at, 1 + rng() % 8);
          break;
        case 1:
          text[at] = alphabet[rng() % alphabet.size()];
          break;
        default:
          text.insert(at, 1, alphabet[rng() % alphabet.size()]);
          break;
      }
    }
    try {
      Schema::parse(text, "mangled.idl");
      ++parsed;
    } catch (const IdlError& e) {
      ASSERT_EQ(std::string(e.what()).rfind("mangled.idl:", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 1000);
  EXPECT_EQ(parsed + refused, 2000);
}
