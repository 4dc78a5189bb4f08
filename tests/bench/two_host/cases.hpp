#pragma once
// The cases of vigor_bench_two_host (issue 16): what crosses from the vision host to the control
// host, how often, and what the router does to it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vigor::bench::two_host {

enum class Payload { kVelocityScrew, kImage };

struct CaseSpec {
  std::string name;
  Payload payload = Payload::kVelocityScrew;
  // 100 Hz for both: the upper end of what a servo sends (it answers every camera frame and
  // idles slower), and the same rate as the images, so the cases differ by the payload alone.
  // At 100 Hz a 10 s case also has 1000 samples, enough for a p99 that is not one outlier.
  double rate_hz = 100;
  uint32_t width = 0;  // mono8 images
  uint32_t height = 0;
  int loss_one_in = 0;  // router drops one forwarded packet in n during the case; 0: none

  size_t image_bytes() const { return static_cast<size_t>(width) * height; }
  std::string type_name() const { return payload == Payload::kImage ? "Image" : "VelocityScrew"; }
  std::string qos_name() const { return payload == Payload::kImage ? "image" : "command"; }
  std::string topic() const { return "bench/two_host/" + name; }
};

// In the order they run.
const std::vector<CaseSpec>& all_cases();
const CaseSpec* find_case(const std::string& name);  // nullptr if unknown
std::string case_names();                            // "a, b, c", for messages

}  // namespace vigor::bench::two_host
