#pragma once
// Decoding of a serialized CDR payload into JSON, given the payload's type from a Schema.
//
// The payload is what Fast DDS puts in an RTPS serialized payload (and what an MCAP `cdr` message
// holds): a 4-byte encapsulation header (00 00 = CDR big endian, 00 01 = CDR little endian), then
// the data in classic CDR as Fast CDR 1.0 writes it: each primitive aligned to its size (8-byte
// types to 8) counted from the first byte after the header; a string is a uint32 length that
// counts a terminating NUL, then the characters and the NUL; a sequence is a uint32 count, then
// its elements; an enum is a uint32; a boolean one byte; arrays and structs have no header.
//
// JSON mapping: structs → objects in declaration order; integers exact (64-bit included);
// booleans; enums → the enumerator's name (a number if the value is not an enumerator);
// strings → strings (invalid UTF-8 is kept as bytes: dump with error_handler_t::replace);
// char arrays and sequences → a string up to the first NUL (see DecodeOptions); long octet
// arrays and sequences → {"length": N, "head": [first bytes]} unless DecodeOptions::full.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string_view>

#include "vigor/idl_reflect/schema.hpp"

namespace vigor::idl_reflect {

using Json = nlohmann::ordered_json;

// A payload that does not fit its type: too short (names the field and the offset), an unknown
// encapsulation, a sequence longer than the bytes left. Never a crash, never a huge allocation.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DecodeOptions {
  bool full = false;                  // every byte of long octet arrays and sequences
  size_t summarize_octets_over = 64;  // octet arrays/sequences longer than this are summarised
  size_t head_bytes = 16;             // bytes shown in a summary
  bool enum_names = true;             // false: enums as numbers
  bool chars_as_strings = true;       // false: char arrays/sequences as arrays of 1-char strings
};

// The value of `type` serialized in `payload` (encapsulation header included).
Json decode(const Type& type, std::span<const uint8_t> payload, const DecodeOptions& options = {});
// Same, the type found by its scoped name in `schema` (std::out_of_range if it is not there).
Json decode(const Schema& schema, std::string_view type_name, std::span<const uint8_t> payload,
            const DecodeOptions& options = {});

}  // namespace vigor::idl_reflect
