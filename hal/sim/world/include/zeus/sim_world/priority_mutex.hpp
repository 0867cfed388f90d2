// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for state a real-time thread shares
// with lower-priority ones: zeus-sim's car thread (SCHED_FIFO on the bench) and its camera
// thread (normal scheduling) both read the session, and with a plain mutex a camera thread
// preempted while holding it would stall the car's CAN reports for as long as it waits for a
// core (priority inversion). Lockable, so std::lock_guard takes it.
#pragma once

#include <pthread.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace zeus::sim_world {

class PriorityMutex {
 public:
  PriorityMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    const int e = pthread_mutex_init(&mutex_, &attr);
    pthread_mutexattr_destroy(&attr);
    if (e != 0) throw std::runtime_error(std::string("pthread_mutex_init: ") + std::strerror(e));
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

}  // namespace zeus::sim_world
