// The threads of this process as Linux lists them (/proc/self/task): zeusd gives Cyclone's
// receive threads real-time priority, and finds them by the name each gives itself.
// A thread is created with its creator's name and renames itself once it runs, so a thread
// found under the creator's name may simply not have started yet; wait_until_named() bridges
// that (on a loaded machine a new thread can wait many milliseconds for its first slice).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <set>
#include <string>

namespace zeus::daemon {

std::set<pid_t> process_thread_ids();
// The thread's name (comm), "" once it has exited.
std::string thread_name(pid_t tid);
// Waits until none of `threads` still carries `creator_name`; false if some still do at the
// timeout (they are left out of whatever the caller does by name).
bool wait_until_named(const std::set<pid_t>& threads, const std::string& creator_name,
                      std::chrono::milliseconds timeout);

}  // namespace zeus::daemon
