#pragma once
// Tokens of an IDL text. Comments and preprocessor lines (`#pragma`, stray `#line`) are skipped.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vigor::idl_reflect::detail {

struct Token {
  enum class Kind { kIdentifier, kInteger, kFloat, kString, kChar, kPunct, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;      // identifier, punctuation ("::" or one character), literal as written
  uint64_t integer = 0;  // kInteger
  double number = 0;     // kFloat
  std::string value;     // kString, kChar: unescaped
  int line = 1;
  int column = 1;
};

// Throws IdlError "<origin>:<line>:<column>: ..." on a character no IDL token starts with.
std::vector<Token> tokenize(std::string_view text, const std::string& origin);

std::string describe(const Token& token);  // "identifier 'foo'", "'}'", "end of input"

}  // namespace vigor::idl_reflect::detail
