#include "vigor/runtime/stop_signal.hpp"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace vigor::runtime {
namespace {
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
std::mutex g_mutex;
std::condition_variable g_cv;

void notify() {
  std::lock_guard lock(g_mutex);
  g_cv.notify_all();
}
}  // namespace

void StopSignal::install() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig) == 0) {
          g_signal = sig;
          g_requested = true;
          notify();
        }
      }
    }).detach();
  });
}

bool StopSignal::requested() { return g_requested.load(); }

void StopSignal::request() {
  g_requested = true;
  notify();
}

bool StopSignal::wait_for(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(g_mutex);
  return g_cv.wait_for(lock, timeout, [] { return g_requested.load(); });
}

int StopSignal::signal_number() { return g_signal.load(); }

}  // namespace vigor::runtime
