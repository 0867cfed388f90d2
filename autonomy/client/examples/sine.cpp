// Connects to zeusd, arms, engages and steers a 0.2 Hz sine wave for 20 s at walking pace.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <zeus/client/client.hpp>

int main() {
  using namespace std::chrono_literals;
  zeus::client::ClientConfig config;
  config.name = "sine-example";
  zeus::client::Client car(config);
  if (!car.wait_for_daemon(5s)) return std::puts("zeusd not found"), 1;
  zeus::client::Command command;  // engaging needs a fresh command; shift with the brake held
  command.brake_fraction = 0.3;
  command.gear = zeus::client::Gear::kDrive;
  auto reply = car.arm();
  for (int i = 0; reply && i < 5; ++i) car.send(command), std::this_thread::sleep_for(20ms);
  if (reply) reply = car.engage();
  if (!reply) return std::printf("refused: %s\n", reply.reason.c_str()), 1;
  for (auto start = std::chrono::steady_clock::now(), now = start; now - start < 20s;
       now = std::chrono::steady_clock::now(), std::this_thread::sleep_for(20ms)) {
    const double t = std::chrono::duration<double>(now - start).count();
    const double speed = car.vehicle_state().value_or(zeus::client::VehicleState{}).speed_mps;
    command.steer_rad = 0.2 * std::sin(2 * M_PI * 0.2 * t);
    command.brake_fraction = t < 0.5 ? 0.3 : 0.0;
    command.accel_mps2 = t > 0.5 && speed < 1.5 ? 0.3 : 0.0;
    car.send(command);
  }
  return car.disengage() ? 0 : 1;
}
