#pragma once
// A serialized sample of one of our types (the bytes a DataWriter sends and an MCAP `cdr` message
// holds: the 4-byte encapsulation header, then the CDR body) decoded into its generated type, as
// the type's PubSubType does inside Fast DDS. For code that receives raw payloads (recorder,
// player, plot) but knows which of our types they are; a type known only by its IDL text needs
// vigor_idl_reflect instead.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstdint>
#include <span>

namespace vigor::msg {

// False if the bytes do not hold a `Msg` (too short, or a count larger than the payload).
template <class Msg>
bool from_cdr(std::span<const std::uint8_t> payload, Msg& out) {
  // Fast CDR only reads here; the cast is for its constructor's signature.
  eprosima::fastcdr::FastBuffer buffer(
      const_cast<char*>(reinterpret_cast<const char*>(payload.data())), payload.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    out.deserialize(cdr);
    return true;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

}  // namespace vigor::msg
