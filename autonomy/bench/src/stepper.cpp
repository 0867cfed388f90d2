#include "zeus/bench/stepper.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstring>

#include "zeus/bench/sim_control.hpp"

namespace zeus::bench {

Stepper::Stepper(std::filesystem::path control_socket, std::chrono::milliseconds step,
                 int realtime_priority)
    : socket_(std::move(control_socket)),
      step_(step),
      realtime_priority_(realtime_priority),
      thread_([this] { run(); }) {}

Stepper::~Stepper() {
  stop_ = true;
  thread_.join();
}

LockstepFigures Stepper::figures() const {
  std::lock_guard lock(mutex_);
  return figures_;
}

void Stepper::run() {
  using clock = std::chrono::steady_clock;
  if (realtime_priority_ > 0) {
    sched_param param{};
    param.sched_priority = realtime_priority_;
    if (const int e = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param); e != 0) {
      std::lock_guard lock(mutex_);
      figures_.problem = std::string("the stepper runs without SCHED_FIFO: ") + std::strerror(e);
    }
  }
  SimControl sim(socket_);
  const nlohmann::json request{{"cmd", "step"}, {"dt_ms", step_.count()}};
  clock::time_point start{}, next{};
  bool started = false;
  while (!stop_) {
    const auto sent = clock::now();
    const auto reply = sim.request(request, std::chrono::milliseconds(5000));
    const auto now = clock::now();
    if (!reply || !reply->value("ok", false) || !reply->contains("work")) {
      std::lock_guard lock(mutex_);
      // A refused step is worth reporting; an unreachable simulator is not (it is starting, or
      // it has stopped, which the supervisor reports).
      if (reply) figures_.problem = reply->dump();
      // Not up yet, or gone (the supervisor reports a simulator that died).
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    if (!started) start = next = sent, started = true;
    const auto& w = reply->at("work");
    {
      std::lock_guard lock(mutex_);
      figures_.sim_s = w.value("sim_s", 0.0);
      figures_.work_s = w.value("total_s", 0.0);
      figures_.vehicle_s = w.value("vehicle_s", 0.0);
      figures_.gnss_s = w.value("gnss_s", 0.0);
      figures_.lidar_s = w.value("lidar_s", 0.0);
      figures_.camera_s = w.value("camera_s", 0.0);
      figures_.lidar_rays = w.value("lidar_rays", std::uint64_t{0});
      figures_.lidar_packets = w.value("lidar_packets", std::uint64_t{0});
      figures_.camera_frames = w.value("camera_frames", std::uint64_t{0});
      figures_.slowest_step_s =
          std::max(figures_.slowest_step_s, std::chrono::duration<double>(now - sent).count());
      ++figures_.steps;
      const double wall_s = std::chrono::duration<double>(now - start).count();
      figures_.behind_s =
          std::max(figures_.behind_s, wall_s - static_cast<double>(figures_.steps) *
                                                   std::chrono::duration<double>(step_).count());
    }
    // The next step when its simulated time is due on the wall clock; a step that took longer
    // than its share leaves simulated time behind (counted above), it is not made up in a burst.
    next += step_;
    if (next < now) next = now;
    std::this_thread::sleep_until(next);
  }
}

}  // namespace zeus::bench
