// Recursive-descent parser for the IDL subset of schema.hpp (grammar of OMG IDL 4.2, §7.4).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "idl_lexer.hpp"
#include "vigor/idl_reflect/schema.hpp"

namespace vigor::idl_reflect {

namespace {

using detail::Token;

class Parser {
 public:
  Parser(std::string_view text, const std::string& origin, Schema& schema)
      : tokens_(detail::tokenize(text, origin)), origin_(origin), schema_(schema) {}

  void specification() {
    while (!peek_end()) definition();
  }

 private:
  struct Annotations {
    std::optional<int64_t> value;  // @value(n) on an enumerator
  };

  // --- token helpers -------------------------------------------------------------------------
  const Token& peek(size_t ahead = 0) const {
    return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)];
  }
  bool peek_end() const { return peek().kind == Token::Kind::kEnd; }
  bool is_punct(const std::string& p, size_t ahead = 0) const {
    return peek(ahead).kind == Token::Kind::kPunct && peek(ahead).text == p;
  }
  bool is_word(const std::string& w, size_t ahead = 0) const {
    return peek(ahead).kind == Token::Kind::kIdentifier && peek(ahead).text == w;
  }
  const Token& next() {
    const Token& t = peek();
    if (pos_ < tokens_.size() - 1) ++pos_;
    return t;
  }
  void expect_punct(const std::string& p, const std::string& context) {
    if (!is_punct(p))
      fail(peek(), "expected '" + p + "' " + context + ", found " + describe(peek()));
    next();
  }
  std::string expect_identifier(const std::string& what) {
    if (peek().kind != Token::Kind::kIdentifier) {
      fail(peek(), "expected " + what + ", found " + describe(peek()));
    }
    return next().text;
  }
  // Two adjacent one-character tokens ("<<", ">>"): the lexer keeps them apart so that
  // `sequence<sequence<long>>` closes twice.
  bool is_double_punct(const std::string& c) const {
    return is_punct(c) && is_punct(c, 1) && peek(1).line == peek().line &&
           peek(1).column == peek().column + 1;
  }
  [[noreturn]] void fail(const Token& at, const std::string& what) const {
    throw IdlError(origin_ + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                   ": " + what);
  }

  std::string scoped(const std::string& name) const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s + name;
  }

  // --- definitions ---------------------------------------------------------------------------
  void definition() {
    annotations();  // none of them matters for a definition's layout
    const Token& t = peek();
    if (is_punct(";")) {
      next();
      return;
    }
    if (t.kind != Token::Kind::kIdentifier) {
      fail(t, "expected a definition (module, struct, enum, const, typedef), found " + describe(t));
    }
    static const std::set<std::string> unsupported{
        "union",    "interface", "bitmask", "bitset",    "exception", "valuetype", "native",
        "abstract", "local",     "custom",  "eventtype", "component", "home",      "porttype"};
    if (t.text == "module") {
      module();
    } else if (t.text == "struct") {
      struct_definition();
    } else if (t.text == "enum") {
      enum_definition();
    } else if (t.text == "const") {
      const_definition();
    } else if (t.text == "typedef") {
      typedef_definition();
    } else if (unsupported.count(t.text)) {
      fail(t,
           "'" + t.text + "' is not supported (supported: module, struct, enum, const, typedef)");
    } else {
      fail(t, "expected a definition (module, struct, enum, const, typedef), found " + describe(t));
    }
  }

  void module() {
    next();
    const std::string name = expect_identifier("a module name");
    expect_punct("{", "after 'module " + name + "'");
    scope_.push_back(name);
    while (!is_punct("}")) {
      if (peek_end())
        fail(peek(), "expected '}' closing module '" + name + "', found end of input");
      definition();
    }
    next();
    scope_.pop_back();
    expect_punct(";", "after the '}' of module '" + name + "'");
  }

  void struct_definition() {
    const Token& start = next();
    const Token& name_at = peek();
    const std::string name = expect_identifier("a struct name");
    const std::string full = scoped(name);
    if (is_punct(";")) {  // forward declaration
      next();
      return;
    }
    check_new_name(full, name_at);
    Type type;
    type.kind = Type::Kind::kStruct;
    type.name = full;
    type.line = start.line;
    if (is_punct(":")) {
      next();
      const Token& at = peek();
      const Type* base = resolve_type(scoped_name(), at);
      if (base->kind != Type::Kind::kStruct) fail(at, "a struct can only inherit from a struct");
      type.base = base;
      type.members = base->members;
    }
    expect_punct("{", "after 'struct " + name + "'");
    while (!is_punct("}")) {
      if (peek_end())
        fail(peek(), "expected '}' closing struct '" + name + "', found end of input");
      member(type);
    }
    next();
    expect_punct(";", "after the '}' of struct '" + name + "'");
    schema_.name(full, schema_.add(std::move(type)));
  }

  void member(Type& owner) {
    annotations();  // @key, @id...: no effect on the classic CDR layout
    const Type* type = type_spec();
    do {
      const Token& at = peek();
      auto [name, declared] = declarator(type);
      for (const auto& m : owner.members) {
        if (m.name == name)
          fail(at, "member '" + name + "' is declared twice in struct '" + owner.name + "'");
      }
      owner.members.push_back(Member{name, declared});
    } while (is_punct(",") && (next(), true));
    expect_punct(";",
                 "after member '" + owner.members.back().name + "' of struct '" + owner.name + "'");
  }

  std::pair<std::string, const Type*> declarator(const Type* type) {
    const std::string name = expect_identifier("a name");
    std::vector<uint32_t> dims;
    while (is_punct("[")) {
      next();
      dims.push_back(positive_bound("array length"));
      expect_punct("]", "after the array length of '" + name + "'");
    }
    for (auto it = dims.rbegin(); it != dims.rend(); ++it) {
      Type array;
      array.kind = Type::Kind::kArray;
      array.bound = *it;
      array.element = type;
      type = schema_.add(std::move(array));
    }
    return {name, type};
  }

  void enum_definition() {
    const Token& start = next();
    const Token& name_at = peek();
    const std::string name = expect_identifier("an enum name");
    const std::string full = scoped(name);
    check_new_name(full, name_at);
    Type type;
    type.kind = Type::Kind::kEnum;
    type.name = full;
    type.line = start.line;
    expect_punct("{", "after 'enum " + name + "'");
    int64_t value = 0;
    while (!is_punct("}")) {
      const Annotations ann = annotations();
      const Token& at = peek();
      const std::string enumerator = expect_identifier("an enumerator of enum '" + name + "'");
      if (ann.value) value = *ann.value;
      if (value < 0 || value > std::numeric_limits<uint32_t>::max()) {
        fail(at, "enumerator '" + enumerator + "' is out of the 32-bit range");
      }
      for (const auto& e : type.enumerators) {
        if (e.name == enumerator) fail(at, "enumerator '" + enumerator + "' is declared twice");
      }
      type.enumerators.push_back(Enumerator{enumerator, static_cast<uint32_t>(value)});
      // IDL scopes enumerators like C: beside the enum, usable in constant expressions.
      schema_.set_constant(scoped(enumerator), value);
      ++value;
      if (is_punct(",")) {
        next();
      } else if (!is_punct("}")) {
        fail(peek(), "expected ',' or '}' after enumerator '" + enumerator + "', found " +
                         describe(peek()));
      }
    }
    if (type.enumerators.empty()) fail(peek(), "enum '" + name + "' has no enumerator");
    next();
    expect_punct(";", "after the '}' of enum '" + name + "'");
    schema_.name(full, schema_.add(std::move(type)));
  }

  void const_definition() {
    next();
    const Token& type_at = peek();
    const Type* type = type_spec();
    const Token& name_at = peek();
    const std::string name = expect_identifier("a constant name");
    expect_punct("=", "after 'const ... " + name + "'");
    const Token& value_at = peek();
    ConstValue value = expression();
    expect_punct(";", "after the value of constant '" + name + "'");
    const std::string full = scoped(name);
    if (schema_.constant(full)) fail(name_at, "constant '" + full + "' is defined twice");
    // Keep the value in the declared type's family.
    if (type->kind == Type::Kind::kString) {
      if (!std::holds_alternative<std::string>(value)) fail(value_at, "expected a string value");
    } else if (type->kind == Type::Kind::kPrimitive && type->primitive == Primitive::kBoolean) {
      if (!std::holds_alternative<bool>(value)) fail(value_at, "expected TRUE or FALSE");
    } else if (type->kind == Type::Kind::kPrimitive &&
               (type->primitive == Primitive::kFloat32 || type->primitive == Primitive::kFloat64)) {
      if (auto* i = std::get_if<int64_t>(&value)) value = static_cast<double>(*i);
      if (!std::holds_alternative<double>(value)) fail(value_at, "expected a number");
    } else if (type->kind == Type::Kind::kPrimitive || type->kind == Type::Kind::kEnum) {
      if (!std::holds_alternative<int64_t>(value)) fail(value_at, "expected an integer");
    } else {
      fail(type_at, "a constant must have a primitive, string or enum type");
    }
    schema_.set_constant(full, value);
  }

  void typedef_definition() {
    next();
    const Type* type = type_spec();
    do {
      const Token& at = peek();
      auto [name, declared] = declarator(type);
      const std::string full = scoped(name);
      check_new_name(full, at);
      schema_.name(full, declared);
    } while (is_punct(",") && (next(), true));
    expect_punct(";", "after typedef");
  }

  void check_new_name(const std::string& full, const Token& at) {
    if (const Type* existing = schema_.find(full)) {
      fail(at, "'" + full + "' is already defined" +
                   (existing->line ? " at line " + std::to_string(existing->line) : std::string()));
    }
  }

  // Skips annotations ("@key", "@default(3)", "@verbatim(language="c", text="...")"); keeps
  // @value; refuses the ones that change the CDR layout.
  Annotations annotations() {
    Annotations ann;
    while (is_punct("@")) {
      const Token& at = next();
      const std::string name = scoped_name();
      if (name == "optional" || name == "external" || name == "mutable" ||
          name == "extensibility") {
        // @extensibility(FINAL/APPENDABLE) is the same as none in classic CDR; MUTABLE is not.
        if (name == "extensibility" && is_punct("(") &&
            (is_word("FINAL", 1) || is_word("APPENDABLE", 1))) {
        } else {
          fail(at, "annotation @" + name + " changes the CDR layout and is not supported");
        }
      }
      if (is_punct("(")) {
        if (name == "value") {
          next();
          const Token& vat = peek();
          ConstValue v = expression();
          if (!std::holds_alternative<int64_t>(v)) fail(vat, "@value expects an integer");
          ann.value = std::get<int64_t>(v);
          expect_punct(")", "after @value(...)");
        } else {
          skip_balanced();
        }
      }
    }
    return ann;
  }

  void skip_balanced() {
    const Token& open = next();
    int depth = 1;
    while (depth > 0) {
      if (peek_end()) fail(open, "unbalanced '(' in annotation");
      if (is_punct("(")) ++depth;
      if (is_punct(")")) --depth;
      next();
    }
  }

  // --- types ---------------------------------------------------------------------------------
  const Type* primitive(Primitive p) {
    auto it = primitives_.find(p);
    if (it != primitives_.end()) return it->second;
    Type t;
    t.kind = Type::Kind::kPrimitive;
    t.primitive = p;
    return primitives_[p] = schema_.add(std::move(t));
  }

  const Type* type_spec() {
    const Token& t = peek();
    if (t.kind == Token::Kind::kPunct && t.text == "::") return resolve_type(scoped_name(), t);
    if (t.kind != Token::Kind::kIdentifier) fail(t, "expected a type, found " + describe(t));
    const std::string& w = t.text;
    static const std::map<std::string, Primitive> simple{
        {"boolean", Primitive::kBoolean}, {"octet", Primitive::kOctet},
        {"char", Primitive::kChar},       {"float", Primitive::kFloat32},
        {"double", Primitive::kFloat64},  {"int8", Primitive::kInt8},
        {"uint8", Primitive::kUint8},     {"int16", Primitive::kInt16},
        {"uint16", Primitive::kUint16},   {"int32", Primitive::kInt32},
        {"uint32", Primitive::kUint32},   {"int64", Primitive::kInt64},
        {"uint64", Primitive::kUint64}};
    if (auto it = simple.find(w); it != simple.end()) {
      next();
      return primitive(it->second);
    }
    if (w == "short") {
      next();
      return primitive(Primitive::kInt16);
    }
    if (w == "long") {
      next();
      if (is_word("long")) {
        next();
        return primitive(Primitive::kInt64);
      }
      if (is_word("double")) fail(t, "'long double' is not supported");
      return primitive(Primitive::kInt32);
    }
    if (w == "unsigned") {
      next();
      if (is_word("short")) {
        next();
        return primitive(Primitive::kUint16);
      }
      if (is_word("long")) {
        next();
        if (is_word("long")) {
          next();
          return primitive(Primitive::kUint64);
        }
        return primitive(Primitive::kUint32);
      }
      fail(peek(), "expected 'short' or 'long' after 'unsigned', found " + describe(peek()));
    }
    if (w == "string") {
      next();
      Type s;
      s.kind = Type::Kind::kString;
      if (is_punct("<")) {
        next();
        s.bound = positive_bound("string bound");
        expect_punct(">", "after the string bound");
      }
      return schema_.add(std::move(s));
    }
    if (w == "sequence") {
      next();
      expect_punct("<", "after 'sequence'");
      Type s;
      s.kind = Type::Kind::kSequence;
      s.element = type_spec();
      if (is_punct(",")) {
        next();
        s.bound = positive_bound("sequence bound");
      }
      expect_punct(">", "closing 'sequence<'");
      return schema_.add(std::move(s));
    }
    static const std::set<std::string> unsupported{"wchar",  "wstring", "fixed",    "any",
                                                   "Object", "map",     "ValueBase"};
    if (unsupported.count(w)) fail(t, "type '" + w + "' is not supported");
    return resolve_type(scoped_name(), t);
  }

  std::string scoped_name() {
    std::string name;
    if (is_punct("::")) {
      next();
      name = "::";
    }
    name += expect_identifier("a name");
    while (is_punct("::")) {
      next();
      name += "::" + expect_identifier("a name after '::'");
    }
    return name;
  }

  // Candidates for `name` seen from the current scope, innermost first (IDL 4.2 §7.5.2).
  std::vector<std::string> candidates(const std::string& name) const {
    if (name.substr(0, 2) == "::") return {name.substr(2)};
    std::vector<std::string> out;
    for (size_t depth = scope_.size() + 1; depth-- > 0;) {
      std::string prefix;
      for (size_t i = 0; i < depth; ++i) prefix += scope_[i] + "::";
      out.push_back(prefix + name);
    }
    return out;
  }

  const Type* resolve_type(const std::string& name, const Token& at) const {
    for (const auto& c : candidates(name)) {
      if (const Type* t = schema_.find(c)) return t;
    }
    fail(at, "unknown type '" + name + "'" +
                 (scope_.empty() ? std::string() : " (looked up from scope '" + scoped("") + "')"));
  }

  // --- constant expressions ------------------------------------------------------------------
  uint32_t positive_bound(const std::string& what) {
    const Token& at = peek();
    ConstValue v = expression();
    const int64_t* i = std::get_if<int64_t>(&v);
    if (!i) fail(at, what + " must be an integer");
    if (*i <= 0 || *i > std::numeric_limits<uint32_t>::max()) {
      fail(at, what + " must be between 1 and 4294967295, got " + std::to_string(*i));
    }
    return static_cast<uint32_t>(*i);
  }

  ConstValue expression() { return binary(0); }

  // Precedence levels, loosest first: | ^ & shift additive multiplicative.
  ConstValue binary(int level) {
    if (level == 6) return unary();
    ConstValue left = binary(level + 1);
    while (true) {
      const Token& at = peek();
      std::string op;
      if (level == 0 && is_punct("|")) op = "|";
      if (level == 1 && is_punct("^")) op = "^";
      if (level == 2 && is_punct("&")) op = "&";
      if (level == 3 && is_double_punct("<")) op = "<<";
      if (level == 3 && is_double_punct(">")) op = ">>";
      if (level == 4 && (is_punct("+") || is_punct("-"))) op = peek().text;
      if (level == 5 && (is_punct("*") || is_punct("/") || is_punct("%"))) op = peek().text;
      if (op.empty()) return left;
      next();
      if (op.size() == 2) next();
      ConstValue right = binary(level + 1);
      left = apply(op, left, right, at);
    }
  }

  ConstValue apply(const std::string& op, const ConstValue& a, const ConstValue& b,
                   const Token& at) const {
    const int64_t* ia = std::get_if<int64_t>(&a);
    const int64_t* ib = std::get_if<int64_t>(&b);
    if (ia && ib) {
      if ((op == "/" || op == "%") && *ib == 0) fail(at, "division by zero");
      if (op == "|") return *ia | *ib;
      if (op == "^") return *ia ^ *ib;
      if (op == "&") return *ia & *ib;
      if (op == "<<") return static_cast<int64_t>(static_cast<uint64_t>(*ia) << (*ib & 63));
      if (op == ">>") return *ia >> (*ib & 63);
      if (op == "+") return *ia + *ib;
      if (op == "-") return *ia - *ib;
      if (op == "*") return *ia * *ib;
      if (op == "/") return *ia / *ib;
      if (op == "%") return *ia % *ib;
    }
    auto number = [](const ConstValue& v) -> std::optional<double> {
      if (auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
      if (auto* d = std::get_if<double>(&v)) return *d;
      return std::nullopt;
    };
    auto da = number(a), db = number(b);
    if (da && db && (op == "+" || op == "-" || op == "*" || op == "/")) {
      if (op == "+") return *da + *db;
      if (op == "-") return *da - *db;
      if (op == "*") return *da * *db;
      return *da / *db;
    }
    fail(at, "operator '" + op + "' needs " + (da && db ? "integer" : "numeric") + " operands");
  }

  ConstValue unary() {
    const Token& at = peek();
    if (is_punct("-") || is_punct("+") || is_punct("~")) {
      const std::string op = next().text;
      ConstValue v = unary();
      if (auto* i = std::get_if<int64_t>(&v)) {
        return op == "-" ? -*i : op == "~" ? ~*i : *i;
      }
      if (auto* d = std::get_if<double>(&v); d && op != "~") return op == "-" ? -*d : *d;
      fail(at, "unary '" + op + "' needs a number");
    }
    return primary();
  }

  ConstValue primary() {
    const Token& t = peek();
    switch (t.kind) {
      case Token::Kind::kInteger:
        next();
        if (t.integer > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
          fail(t, "integer " + t.text + " is too large");
        }
        return static_cast<int64_t>(t.integer);
      case Token::Kind::kFloat:
        next();
        return t.number;
      case Token::Kind::kString: {
        next();
        std::string s = t.value;
        while (peek().kind == Token::Kind::kString) s += next().value;  // "a" "b" concatenates
        return s;
      }
      case Token::Kind::kChar:
        next();
        return static_cast<int64_t>(static_cast<unsigned char>(t.value[0]));
      case Token::Kind::kPunct:
        if (t.text == "(") {
          next();
          ConstValue v = expression();
          expect_punct(")", "closing '('");
          return v;
        }
        if (t.text == "::") break;
        fail(t, "expected a constant value, found " + describe(t));
      case Token::Kind::kIdentifier:
        if (t.text == "TRUE") {
          next();
          return true;
        }
        if (t.text == "FALSE") {
          next();
          return false;
        }
        break;
      case Token::Kind::kEnd:
        fail(t, "expected a constant value, found end of input");
    }
    const std::string name = scoped_name();
    for (const auto& c : candidates(name)) {
      if (auto v = schema_.constant(c)) return *v;
    }
    fail(t, "unknown constant '" + name + "'");
  }

  std::vector<Token> tokens_;
  size_t pos_ = 0;
  const std::string& origin_;
  Schema& schema_;
  std::vector<std::string> scope_;
  std::map<Primitive, const Type*> primitives_;
};

}  // namespace

Schema Schema::parse(std::string_view idl_text, const std::string& origin) {
  Schema schema;
  Parser(idl_text, origin, schema).specification();
  return schema;
}

}  // namespace vigor::idl_reflect
