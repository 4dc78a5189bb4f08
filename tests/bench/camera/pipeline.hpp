#pragma once
// One measurement of the camera pipeline on loopback, every stage its own process:
//   dds:    gige_sim -> (GigE Vision) -> camera_gige -> (DDS, loaned frames) -> this process
//   aravis: gige_sim -> (GigE Vision) -> vigor_camera_probe (the Aravis callback alone)
// Latency is the frame's exposure stamp (camera time mapped to host time) to its delivery.

#include <cstdint>
#include <string>

#include "vigor/runtime/participant.hpp"

namespace vigor::bench_camera {

struct RunSpec {
  int width = 640;
  int height = 480;
  double rate_hz = 100;
  int packet_size = 8192;  // the fake camera does not answer packet-size negotiation
  double warmup_s = 1.0;
  double measure_s = 3.0;
  std::string bin_dir;
  bool verbose = false;
};

struct RunResult {
  bool ok = false;  // the pipeline ran (frames arrived); see `error` otherwise
  std::string error;
  uint64_t frames = 0;
  double fps = 0;
  double MBps = 0;                 // payload megabytes (1e6 B) per second
  uint64_t failed_frames = 0;      // frames Aravis gave up on (camera_gige's or the probe's count)
  uint64_t lost_frames = 0;        // sequence gaps at the DDS reader (dropped after capture)
  uint64_t dropped_no_loan = 0;    // camera_gige: no free loan
  uint64_t torn = 0;               // overwritten while read
  double latency_p50_us = 0;  // exposure stamp -> delivery to the reader
  double latency_p99_us = 0;
  double latency_max_us = 0;
  // The same frames split at camera_gige's DataWriter::write (the sample's source timestamp):
  double to_write_p50_us = 0;  // exposure stamp -> write: Aravis, the callback, the copy
  double to_write_p99_us = 0;
  double dds_p50_us = 0;       // write -> delivery: what DDS adds
  double dds_p99_us = 0;
  double copy_us = 0;          // camera_gige's copy into the loan, mean per frame
};

RunResult run_dds(const RunSpec& spec, runtime::Participant& participant);
RunResult run_aravis(const RunSpec& spec);

// Waits until no process holds UDP 127.0.0.1:3956 (GVCP), up to `timeout_s`.
bool wait_gvcp_free(double timeout_s);

}  // namespace vigor::bench_camera
