// zeus-lidar-sim: a Velodyne on the bench. Spins a synthetic scene and sends the real data
// (2368) and position (8308, $GPRMC, PPS locked) packets over UDP on loopback at the sensor's
// packet rate, timestamped with the host's UTC as a GNSS-disciplined sensor would be.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

#include "zeus/hal/clock.hpp"
#include "zeus/io/byte_stream.hpp"
#include "zeus/io/udp_socket.hpp"
#include "zeus/lidar/calibration.hpp"
#include "zeus/sim_lidar/velodyne_simulator.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

bool is_loopback(const zeus::io::UdpEndpoint& endpoint) {
  return (ntohl(endpoint.address.sin_addr.s_addr) >> 24) == 127;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated Velodyne LIDAR: real data/position packets over UDP on loopback"};
  std::string model_name = "vlp16", calibration_path, data_to = "127.0.0.1:2368",
              position_to = "127.0.0.1:8308", return_name = "strongest";
  double rpm = 600, duration_s = 0, sensor_height_m = 1.8, lat_deg = 43.6629, lon_deg = -79.3957;
  double start_azimuth_deg = 0;
  app.add_option("--model", model_name, "vlp16, vlp32c, hdl32e, hdl64e_s2, hdl64e_s3");
  app.add_option("--calibration", calibration_path,
                 "db.xml or ROS yaml (required for vlp32c and hdl64e)");
  app.add_option("--data", data_to, "where data packets go (HOST:PORT on 127.0.0.0/8)");
  app.add_option("--position", position_to, "where position packets go; 'none' disables");
  app.add_option("--rpm", rpm, "rotation speed")->check(CLI::Range(300.0, 1200.0));
  app.add_option("--return-mode", return_name, "strongest, last or dual");
  app.add_option("--duration", duration_s, "seconds to run, 0 = until SIGINT/SIGTERM")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sensor-height", sensor_height_m, "metres above the ground plane")
      ->check(CLI::Range(0.2, 5.0));
  app.add_option("--start-azimuth", start_azimuth_deg, "azimuth at start, degrees");
  app.add_option("--lat", lat_deg, "latitude reported in $GPRMC");
  app.add_option("--lon", lon_deg, "longitude reported in $GPRMC");
  CLI11_PARSE(app, argc, argv);

  using namespace zeus;
  const auto model = lidar::parse_model(model_name);
  if (!model) {
    spdlog::error("--model {}: unknown model", model_name);
    return 2;
  }
  sim_lidar::SimulatorConfig config;
  config.model = *model;
  config.rpm = rpm;
  config.start_azimuth_deg = start_azimuth_deg;
  config.scene = sim_lidar::Scene::default_scene(sensor_height_m);
  if (return_name == "strongest") {
    config.return_mode = lidar::ReturnMode::kStrongest;
  } else if (return_name == "last") {
    config.return_mode = lidar::ReturnMode::kLast;
  } else if (return_name == "dual") {
    config.return_mode = lidar::ReturnMode::kDual;
  } else {
    spdlog::error("--return-mode {}: expected strongest, last or dual", return_name);
    return 2;
  }
  try {
    config.calibration = calibration_path.empty() ? lidar::builtin_calibration(*model)
                                                  : lidar::load_calibration(calibration_path);
  } catch (const lidar::CalibrationError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const io::UdpEndpoint data_endpoint = io::UdpEndpoint::parse(data_to);
    std::optional<io::UdpEndpoint> position_endpoint;
    if (position_to != "none") position_endpoint = io::UdpEndpoint::parse(position_to);
    if (!is_loopback(data_endpoint) || (position_endpoint && !is_loopback(*position_endpoint))) {
      spdlog::error("zeus-lidar-sim only sends to 127.0.0.0/8 (bench safety)");
      return 2;
    }
    io::UdpSocket socket = io::UdpSocket::bind("127.0.0.1:0");
    sim_lidar::VelodyneSimulator simulator(config);
    const auto warm_start = std::chrono::steady_clock::now();
    simulator.warm_up();
    spdlog::info(
        "ray cast the scene for every laser and azimuth in {:.2f} s",
        std::chrono::duration<double>(std::chrono::steady_clock::now() - warm_start).count());
    config.start_utc_ns = zeus::hal::realtime_ns();
    simulator.restart(config.start_utc_ns);
    const double period_ns = 1e9 / simulator.packets_per_second();
    spdlog::info("{} {} rpm, {:.0f} packets/s to {}{}", lidar::to_string(*model), rpm,
                 simulator.packets_per_second(), data_endpoint.to_string(),
                 position_endpoint ? ", position to " + position_endpoint->to_string() : "");

    std::array<std::uint8_t, lidar::kDataPacketBytes> data{};
    std::array<std::uint8_t, lidar::kPositionPacketBytes> position{};
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t start_utc = config.start_utc_ns;
    std::uint64_t sent = 0, dropped = 0;
    std::int64_t next_position_s = start_utc / 1'000'000'000 + 1;
    while (!g_stop) {
      const auto elapsed_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::steady_clock::now() - start)
                                  .count();
      if (duration_s > 0 && static_cast<double>(elapsed_ns) > duration_s * 1e9) break;
      // Send every packet that is due, then sleep to the next millisecond boundary.
      const auto due = static_cast<std::uint64_t>(static_cast<double>(elapsed_ns) / period_ns) + 1;
      for (; sent + dropped < due && !g_stop;) {
        const auto n = sent + dropped;
        const std::int64_t utc =
            start_utc + static_cast<std::int64_t>(static_cast<double>(n) * period_ns);
        if (position_endpoint && utc / 1'000'000'000 >= next_position_s) {
          simulator.position_packet(utc, lat_deg, lon_deg, position);
          socket.send_to(position, *position_endpoint);
          next_position_s = utc / 1'000'000'000 + 1;
        }
        simulator.data_packet(utc, data);
        if (socket.send_to(data, data_endpoint)) {
          ++sent;
        } else {
          ++dropped;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    spdlog::info("stopped: {} packets sent, {} dropped (send buffer full)", sent, dropped);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
