#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <zeus/client/client.hpp>
int main() {
  using namespace std::chrono_literals;
  using namespace zeus::client;
  Client car({.name = "sine-example"});
  if (!car.wait_for_daemon(5s) || !car.wait_for_vehicle(5s)) return std::puts("no zeusd/car"), 1;
  // Steers a 0.2 Hz sine for 20 s. Engaging needs a fresh command; D needs the brake held.
  Command command{.brake_fraction = 0.5, .gear = Gear::kDrive};
  auto reply = car.arm();
  for (int i = 0; reply && i < 5; ++i) car.send(command), std::this_thread::sleep_for(20ms);
  if (reply) reply = car.engage();
  if (!reply) return std::printf("refused: %s\n", reply.reason.c_str()), 1;
  for (auto start = std::chrono::steady_clock::now(), now = start; now - start < 20s;
       now = std::chrono::steady_clock::now(), std::this_thread::sleep_for(20ms)) {
    const double t = std::chrono::duration<double>(now - start).count();
    const auto state = car.vehicle_state().value_or(VehicleState{});
    const bool drive = state.gear == Gear::kDrive;  // keep the brake until the car reports D
    if (!drive && t > 2.0) return std::puts("no shift to D within 2 s"), car.disengage(), 1;
    command.steer_rad = 0.2 * std::sin(2 * M_PI * 0.2 * t);
    command.brake_fraction = drive ? 0.0 : 0.5;
    command.accel_mps2 = drive && state.speed_mps < 1.5 ? 0.3 : 0.0;
    car.send(command);
  }
  return car.disengage() ? 0 : 1;
}
