#include "idl_lexer.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>

#include "vigor/idl_reflect/schema.hpp"

namespace vigor::idl_reflect::detail {

namespace {

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& origin) : text_(text), origin_(origin) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (true) {
      skip_blanks_and_comments();
      Token t;
      t.line = line_;
      t.column = column_;
      if (pos_ >= text_.size()) {
        tokens.push_back(t);
        return tokens;
      }
      const char c = text_[pos_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        t.kind = Token::Kind::kIdentifier;
        while (pos_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
          t.text += take();
        }
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && pos_ + 1 < text_.size() &&
                  std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])))) {
        number(t);
      } else if (c == '"') {
        t.kind = Token::Kind::kString;
        take();
        t.value = quoted('"', t);
      } else if (c == '\'') {
        t.kind = Token::Kind::kChar;
        take();
        t.value = quoted('\'', t);
        if (t.value.size() != 1) fail(t.line, t.column, "a character literal holds one character");
      } else if (c == ':' && pos_ + 1 < text_.size() && text_[pos_ + 1] == ':') {
        t.kind = Token::Kind::kPunct;
        t.text = "::";
        take();
        take();
      } else if (std::string_view("{}()[]<>;,:=+-*/%&|^~@").find(c) != std::string_view::npos) {
        t.kind = Token::Kind::kPunct;
        t.text = std::string(1, take());
      } else {
        fail(line_, column_, std::string("unexpected character '") + c + "'");
      }
      tokens.push_back(std::move(t));
    }
  }

 private:
  char take() {
    const char c = text_[pos_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    return c;
  }
  bool at(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }

  void skip_blanks_and_comments() {
    bool line_start = column_ == 1;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        take();
        line_start = true;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        take();
      } else if (at("//") || (c == '#' && line_start)) {
        while (pos_ < text_.size() && text_[pos_] != '\n') take();
      } else if (at("/*")) {
        const int line = line_, column = column_;
        take();
        take();
        while (pos_ < text_.size() && !at("*/")) take();
        if (pos_ >= text_.size()) fail(line, column, "unterminated comment");
        take();
        take();
      } else {
        return;
      }
    }
  }

  void number(Token& t) {
    const size_t start = pos_;
    bool is_float = false;
    if (at("0x") || at("0X")) {
      take();
      take();
      while (pos_ < text_.size() && std::isxdigit(static_cast<unsigned char>(text_[pos_]))) take();
    } else {
      while (pos_ < text_.size()) {
        const char c = text_[pos_];
        if (std::isdigit(static_cast<unsigned char>(c))) {
          take();
        } else if (c == '.' || c == 'e' || c == 'E') {
          is_float = true;
          take();
          if ((c == 'e' || c == 'E') && pos_ < text_.size() &&
              (text_[pos_] == '+' || text_[pos_] == '-')) {
            take();
          }
        } else {
          break;
        }
      }
    }
    std::string digits(text_.substr(start, pos_ - start));
    // A float may end in a d/D/f/F suffix.
    if (is_float && pos_ < text_.size() &&
        std::string_view("fFdD").find(text_[pos_]) != std::string_view::npos) {
      take();
    }
    t.text = std::string(text_.substr(start, pos_ - start));
    if (pos_ < text_.size() &&
        (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      fail(t.line, t.column, "malformed number '" + t.text + text_[pos_] + "'");
    }
    char* end = nullptr;
    errno = 0;
    if (is_float) {
      t.kind = Token::Kind::kFloat;
      t.number = std::strtod(digits.c_str(), &end);
    } else {
      t.kind = Token::Kind::kInteger;
      // Base 0: 0x.. hexadecimal, 0.. octal, else decimal, as in IDL.
      t.integer = std::strtoull(digits.c_str(), &end, 0);
    }
    if (end == nullptr || *end != '\0') fail(t.line, t.column, "malformed number '" + t.text + "'");
    if (errno == ERANGE) fail(t.line, t.column, "number '" + t.text + "' is out of range");
  }

  std::string quoted(char close, const Token& t) {
    std::string out;
    while (true) {
      if (pos_ >= text_.size() || text_[pos_] == '\n') {
        fail(t.line, t.column, "unterminated literal");
      }
      char c = take();
      if (c == close) return out;
      if (c == '\\') {
        if (pos_ >= text_.size()) fail(t.line, t.column, "unterminated literal");
        const char e = take();
        switch (e) {
          case 'n':
            c = '\n';
            break;
          case 't':
            c = '\t';
            break;
          case 'r':
            c = '\r';
            break;
          case '0':
            c = '\0';
            break;
          case '\\':
            c = '\\';
            break;
          case '\'':
            c = '\'';
            break;
          case '"':
            c = '"';
            break;
          default:
            fail(line_, column_ - 1, std::string("unsupported escape '\\") + e + "'");
        }
      }
      out += c;
    }
  }

  [[noreturn]] void fail(int line, int column, const std::string& what) const {
    throw IdlError(origin_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                   what);
  }

  std::string_view text_;
  const std::string& origin_;
  size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
};

}  // namespace

std::vector<Token> tokenize(std::string_view text, const std::string& origin) {
  return Lexer(text, origin).run();
}

std::string describe(const Token& token) {
  switch (token.kind) {
    case Token::Kind::kIdentifier:
      return "identifier '" + token.text + "'";
    case Token::Kind::kInteger:
    case Token::Kind::kFloat:
      return "number " + token.text;
    case Token::Kind::kString:
      return "string \"" + token.value + "\"";
    case Token::Kind::kChar:
      return "character literal";
    case Token::Kind::kPunct:
      return "'" + token.text + "'";
    case Token::Kind::kEnd:
      return "end of input";
  }
  return "?";
}

}  // namespace vigor::idl_reflect::detail
