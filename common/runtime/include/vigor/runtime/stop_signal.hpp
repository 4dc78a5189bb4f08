#pragma once
#include <chrono>

namespace vigor::runtime {

// SIGINT/SIGTERM turned into a stop request. install() blocks both signals in the calling thread
// (call it first in main, before any other thread exists, so every thread inherits the mask) and
// starts one thread that waits for them with sigwait: no work in a signal handler.
class StopSignal {
 public:
  static void install();
  static bool requested();
  static void request();  // as if a signal had arrived (tests, fatal errors)
  // Sleeps up to `timeout`; returns true if a stop was requested.
  static bool wait_for(std::chrono::nanoseconds timeout);
  static int signal_number();  // the signal that stopped us, 0 if none
};

}  // namespace vigor::runtime
