#pragma once
// Errors thrown by vigor_mcap. Every message names the file and, where it applies, the byte offset.

#include <stdexcept>
#include <string>

namespace vigor::mcap {

// Malformed or unreadable file content.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A CRC32 stored in the file does not match the bytes it covers.
class CrcError : public McapError {
 public:
  using McapError::McapError;
};

// Writing failed (disk full, I/O error). The file has been left valid up to the last complete
// chunk; the writer refuses further writes.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& message, int error_number)
      : std::runtime_error(message), error_number_(error_number) {}
  int error_number() const { return error_number_; }  // errno, e.g. ENOSPC

 private:
  int error_number_;
};

}  // namespace vigor::mcap
