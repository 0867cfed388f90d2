// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for state a real-time thread
// shares with lower-priority ones. With a plain mutex, a normally scheduled thread preempted
// while holding it (a driver worker, a writer thread, Cyclone's event thread, beside a
// compiler) holds the SCHED_FIFO control thread for as long as that thread waits for a core:
// priority inversion (the suspected cause of a 97 ms step seen on a loaded machine). With
// inheritance the holder
// runs at the waiter's priority until it lets go. Lockable, so std::lock_guard and
// std::unique_lock take it, and std::condition_variable_any waits on it.
#pragma once

#include <pthread.h>

#include <cstring>
#include <system_error>

namespace zeus::hal {

class PriorityMutex {
 public:
  PriorityMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    const int e = pthread_mutex_init(&mutex_, &attr);
    pthread_mutexattr_destroy(&attr);
    if (e != 0) throw std::system_error(e, std::generic_category(), "pthread_mutex_init");
  }
  ~PriorityMutex() { pthread_mutex_destroy(&mutex_); }
  PriorityMutex(const PriorityMutex&) = delete;
  PriorityMutex& operator=(const PriorityMutex&) = delete;

  void lock() { pthread_mutex_lock(&mutex_); }
  void unlock() { pthread_mutex_unlock(&mutex_); }
  bool try_lock() { return pthread_mutex_trylock(&mutex_) == 0; }

 private:
  pthread_mutex_t mutex_;
};

}  // namespace zeus::hal
