#pragma once
// The cases of the transport benchmark (issue 2, item 7): which message, how large, how often,
// and how the one-host profile carries it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vigor::bench {

enum class Payload {
  kVelocityScrew,  // a control command, reliable, SHM transport
  kImageFrame,     // plain image type: data sharing, the producer writes into a loan
  kImage,          // compact image type: serialized, SHM transport of the profile
};

struct CaseSpec {
  std::string name;       // unique, also the key of the peer's command line
  Payload payload;
  uint32_t width = 0;     // Mono8 images only
  uint32_t height = 0;
  double rate_hz = 0;     // nominal send rate
  std::string transport;  // how the one-host profile moves it

  size_t image_bytes() const { return static_cast<size_t>(width) * height; }
  std::string type_name() const;
  std::string data_topic() const { return "bench/" + name; }
  std::string ack_topic() const { return "bench/" + name + "/ack"; }
};

// In the order they run.
std::vector<CaseSpec> all_cases();
// Throws std::invalid_argument naming the known cases.
const CaseSpec& find_case(const std::string& name);

}  // namespace vigor::bench
