// A lockstep bench's clock: steps zeus-sim (`--clock lockstep`) through its control socket at
// the wall clock's pace, so zeusd and the client, which keep wall time, meet a world that moves
// in real time, while zeus-sim reports the wall time each step's work took (the car and GNSS,
// then LIDAR and camera side by side on two threads). Simulated seconds per second of that
// work is the real-time factor the machine sustains with zeusd and the client beside it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

namespace zeus::bench {

struct LockstepFigures {
  double sim_s = 0;                  // simulated time stepped
  double work_s = 0;                 // zeus-sim's work for it (wall time inside the steps)
  double vehicle_s = 0, gnss_s = 0;  // its parts
  double lidar_s = 0, camera_s = 0;
  std::uint64_t lidar_rays = 0, lidar_packets = 0, camera_frames = 0;
  double slowest_step_s = 0;  // the longest step's round trip
  double behind_s = 0;        // how far simulated time fell behind the wall clock, at most
  std::uint64_t steps = 0;
  std::string problem;  // the last step zeus-sim refused ("" = none)

  double real_time_factor() const { return work_s > 0 ? sim_s / work_s : 0; }
  double rays_per_lidar_s() const {
    return lidar_s > 0 ? static_cast<double>(lidar_rays) / lidar_s : 0;
  }
};

class Stepper {
 public:
  // Starts stepping at once (retrying the socket until zeus-sim listens on it); with
  // `realtime_priority` > 0 its thread runs at SCHED_FIFO, since it is the world's clock.
  Stepper(std::filesystem::path control_socket, std::chrono::milliseconds step,
          int realtime_priority = 0);
  ~Stepper();  // stops and joins
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  LockstepFigures figures() const;

 private:
  void run();
  std::filesystem::path socket_;
  std::chrono::milliseconds step_;
  int realtime_priority_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  LockstepFigures figures_;
  std::thread thread_;
};

}  // namespace zeus::bench
