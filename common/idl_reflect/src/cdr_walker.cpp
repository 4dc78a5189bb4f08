#include "cdr_walker.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <limits>

namespace vigor::idl_reflect::detail {

namespace {

size_t saturating_mul(size_t a, size_t b) {
  if (a != 0 && b > std::numeric_limits<size_t>::max() / a)
    return std::numeric_limits<size_t>::max();
  return a * b;
}
size_t saturating_add(size_t a, size_t b) {
  return b > std::numeric_limits<size_t>::max() - a ? std::numeric_limits<size_t>::max() : a + b;
}

}  // namespace

size_t min_size(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kPrimitive:
      return size_of(type.primitive);
    case Type::Kind::kString:
    case Type::Kind::kSequence:
    case Type::Kind::kEnum:
      return 4;
    case Type::Kind::kArray:
      return saturating_mul(type.bound, min_size(*type.element));
    case Type::Kind::kStruct: {
      size_t total = 0;
      for (const auto& m : type.members) total = saturating_add(total, min_size(*m.type));
      return total;
    }
  }
  return 1;
}

CdrWalker::CdrWalker(std::span<const uint8_t> payload, const DecodeOptions& options,
                     std::string root_name)
    : payload_(payload), options_(options), root_name_(std::move(root_name)) {
  if (payload.size() < kHeaderBytes) {
    throw DecodeError(root_name_ + ": payload of " + std::to_string(payload.size()) +
                      " bytes is shorter than the 4-byte encapsulation header");
  }
  const uint8_t kind = payload[1];
  if (payload[0] != 0 || kind > 1) {
    std::string what = "unknown";
    if (payload[0] == 0 && (kind == 2 || kind == 3)) what = "PL_CDR (mutable types)";
    if (payload[0] == 0 && kind >= 6 && kind <= 11) what = "XCDR2";
    char hex[8];
    std::snprintf(hex, sizeof hex, "%02x %02x", payload[0], payload[1]);
    throw DecodeError(root_name_ + ": encapsulation " + hex + " (" + what +
                      ") is not supported: expected 00 00 (CDR big endian) or 00 01 (CDR little "
                      "endian)");
  }
  const bool little = kind == 1;
  swap_ = little != (std::endian::native == std::endian::little);
}

std::string CdrWalker::path() const {
  std::string p;
  for (const auto& c : crumbs_) {
    if (c.member) {
      if (!p.empty()) p += '.';
      p += *c.member;
    } else {
      p += '[';  // piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::string
      p += std::to_string(c.index);
      p += ']';
    }
  }
  return p;
}

void CdrWalker::fail(const std::string& what) const {
  const std::string where = path();
  throw DecodeError(root_name_ + (where.empty() ? "" : "." + where) + ": " + what);
}

void CdrWalker::need(size_t n, const char* what) {
  if (n > payload_.size() - pos_) {
    fail(std::string("payload truncated: ") + what + " needs " + std::to_string(n) +
         " bytes at offset " + std::to_string(pos_) + ", the payload has " +
         std::to_string(payload_.size()) + " bytes");
  }
}

void CdrWalker::align(size_t n) {
  const size_t pad = (n - (pos_ - kHeaderBytes) % n) % n;
  need(pad, "alignment padding");
  pos_ += pad;
}

template <class T>
T CdrWalker::read_raw() {
  align(sizeof(T));
  need(sizeof(T), "a value");
  T v;
  std::memcpy(&v, payload_.data() + pos_, sizeof(T));
  pos_ += sizeof(T);
  if (swap_ && sizeof(T) > 1) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  return v;
}

uint32_t CdrWalker::read_length(const char* what) {
  align(4);
  need(4, what);
  return read_raw<uint32_t>();
}

Json CdrWalker::read_primitive(Primitive p) {
  switch (p) {
    case Primitive::kBoolean:
      return read_raw<uint8_t>() != 0;
    case Primitive::kOctet:
    case Primitive::kUint8:
      return read_raw<uint8_t>();
    case Primitive::kInt8:
      return read_raw<int8_t>();
    case Primitive::kChar: {
      const char c = static_cast<char>(read_raw<uint8_t>());
      return c == '\0' ? std::string() : std::string(1, c);
    }
    case Primitive::kInt16:
      return read_raw<int16_t>();
    case Primitive::kUint16:
      return read_raw<uint16_t>();
    case Primitive::kInt32:
      return read_raw<int32_t>();
    case Primitive::kUint32:
      return read_raw<uint32_t>();
    case Primitive::kInt64:
      return read_raw<int64_t>();
    case Primitive::kUint64:
      return read_raw<uint64_t>();
    case Primitive::kFloat32:
      return read_raw<float>();
    case Primitive::kFloat64:
      return read_raw<double>();
  }
  return nullptr;
}

void CdrWalker::check_count(const Type& element, uint64_t count) {
  const size_t each = std::max<size_t>(1, min_size(element));
  const size_t left = payload_.size() - pos_;
  if (count > left / each) {
    fail("sequence of " + std::to_string(count) + " elements needs at least " +
         std::to_string(saturating_mul(count, each)) + " bytes, only " + std::to_string(left) +
         " are left (payload truncated or not of this type)");
  }
}

void CdrWalker::skip_elements(const Type& element, uint64_t count) {
  if (count == 0) return;
  if (element.kind == Type::Kind::kPrimitive) {
    const size_t size = size_of(element.primitive);
    align(size);
    need(saturating_mul(count, size), "an array");
    pos_ += count * size;
    return;
  }
  for (uint64_t i = 0; i < count; ++i) {
    crumbs_.push_back(Crumb{nullptr, i});
    value(element, nullptr);
    crumbs_.pop_back();
  }
}

void CdrWalker::elements(const Type& element, uint64_t count, Json* out) {
  if (!out) {
    skip_elements(element, count);
    return;
  }
  if (element.is_char() && options_.chars_as_strings) {
    need(count, "characters");
    const char* begin = reinterpret_cast<const char*>(payload_.data() + pos_);
    size_t length = 0;
    while (length < count && begin[length] != '\0') ++length;  // NUL-padded fixed strings
    *out = std::string(begin, length);
    pos_ += count;
    return;
  }
  if (element.is_octet_like() && !options_.full && count > options_.summarize_octets_over) {
    need(count, "bytes");
    Json head = Json::array();
    for (size_t i = 0; i < std::min<uint64_t>(count, options_.head_bytes); ++i) {
      head.push_back(element.primitive == Primitive::kInt8
                         ? Json(static_cast<int8_t>(payload_[pos_ + i]))
                         : Json(payload_[pos_ + i]));
    }
    *out = Json{{"length", count}, {"head", std::move(head)}};
    pos_ += count;
    return;
  }
  *out = Json::array();
  if (element.kind == Type::Kind::kPrimitive) {
    // Bounds once for the whole run; alignment once (elements of one size stay aligned).
    const size_t size = size_of(element.primitive);
    if (count > 0) align(size);
    need(saturating_mul(count, size), "an array");
    for (uint64_t i = 0; i < count; ++i) out->push_back(read_primitive(element.primitive));
    return;
  }
  for (uint64_t i = 0; i < count; ++i) {
    crumbs_.push_back(Crumb{nullptr, i});
    Json item;
    value(element, &item);
    out->push_back(std::move(item));
    crumbs_.pop_back();
  }
}

void CdrWalker::value(const Type& type, Json* out) {
  switch (type.kind) {
    case Type::Kind::kPrimitive: {
      const size_t size = size_of(type.primitive);
      align(size);
      need(size, std::string(idl_name(type.primitive)).c_str());
      if (out) {
        *out = read_primitive(type.primitive);
      } else {
        pos_ += size;
      }
      return;
    }
    case Type::Kind::kString: {
      const uint32_t length = read_length("a string length");
      need(length, "a string");
      if (out) {
        const char* begin = reinterpret_cast<const char*>(payload_.data() + pos_);
        size_t n = length;
        if (n > 0 && begin[n - 1] == '\0') --n;  // the length counts the terminating NUL
        *out = std::string(begin, n);
      }
      pos_ += length;
      return;
    }
    case Type::Kind::kEnum: {
      const uint32_t v = read_length("an enum");
      if (!out) return;
      if (options_.enum_names) {
        for (const auto& e : type.enumerators) {
          if (e.value == v) {
            *out = e.name;
            return;
          }
        }
      }
      *out = v;
      return;
    }
    case Type::Kind::kArray:
      elements(*type.element, type.bound, out);
      return;
    case Type::Kind::kSequence: {
      const uint32_t count = read_length("a sequence length");
      check_count(*type.element, count);
      elements(*type.element, count, out);
      return;
    }
    case Type::Kind::kStruct: {
      if (out) *out = Json::object();
      for (const auto& m : type.members) {
        crumbs_.push_back(Crumb{&m.name, 0});
        if (out) {
          Json field;
          value(*m.type, &field);
          (*out)[m.name] = std::move(field);
        } else {
          value(*m.type, nullptr);
        }
        crumbs_.pop_back();
      }
      return;
    }
  }
}

Json CdrWalker::follow(const Type& type, const std::vector<FieldPath::Step>& steps, size_t i) {
  if (i == steps.size()) {
    Json out;
    value(type, &out);
    return out;
  }
  const FieldPath::Step& step = steps[i];
  if (!step.is_index) {
    // Fields before the wanted one are skipped; the ones after it are never read.
    for (size_t m = 0; m < step.member; ++m) {
      crumbs_.push_back(Crumb{&type.members[m].name, 0});
      value(*type.members[m].type, nullptr);
      crumbs_.pop_back();
    }
    const Member& member = type.members[step.member];
    crumbs_.push_back(Crumb{&member.name, 0});
    Json out = follow(*member.type, steps, i + 1);
    crumbs_.pop_back();
    return out;
  }
  uint64_t count = type.bound;
  if (type.kind == Type::Kind::kSequence) {
    count = read_length("a sequence length");
    check_count(*type.element, count);
  }
  if (step.index >= count) return nullptr;  // not in this sample
  skip_elements(*type.element, step.index);
  crumbs_.push_back(Crumb{nullptr, step.index});
  Json out = follow(*type.element, steps, i + 1);
  crumbs_.pop_back();
  return out;
}

}  // namespace vigor::idl_reflect::detail
