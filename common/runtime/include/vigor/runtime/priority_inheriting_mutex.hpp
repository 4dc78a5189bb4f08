#pragma once
// A mutex whose holder runs at the priority of the highest thread waiting for it
// (PTHREAD_PRIO_INHERIT). The gateway's real-time controller-link thread shares a few small locks
// with normal DDS threads; with a plain std::mutex, a normal thread preempted while holding one
// keeps the real-time thread waiting for as long as the scheduler leaves it off the CPU (a
// priority inversion: on a loaded 2-core host, longer than the controller's 5-cycle watchdog).
// Lockable, so std::lock_guard and std::unique_lock take it.

#include <pthread.h>

#include <system_error>

namespace vigor::runtime {

class PriorityInheritingMutex {
 public:
  PriorityInheritingMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    const int err = pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    if (err == 0) pthread_mutex_init(&mutex_, &attr);
    pthread_mutexattr_destroy(&attr);
    if (err != 0) throw std::system_error(err, std::generic_category(), "PTHREAD_PRIO_INHERIT");
  }
  ~PriorityInheritingMutex() { pthread_mutex_destroy(&mutex_); }
  PriorityInheritingMutex(const PriorityInheritingMutex&) = delete;
  PriorityInheritingMutex& operator=(const PriorityInheritingMutex&) = delete;

  void lock() {
    if (const int err = pthread_mutex_lock(&mutex_); err != 0) {
      throw std::system_error(err, std::generic_category(), "pthread_mutex_lock");
    }
  }
  bool try_lock() { return pthread_mutex_trylock(&mutex_) == 0; }
  void unlock() { pthread_mutex_unlock(&mutex_); }

 private:
  pthread_mutex_t mutex_;
};

}  // namespace vigor::runtime
