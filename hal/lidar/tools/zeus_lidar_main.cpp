// zeus-lidar: decodes Velodyne data from a pcap capture or a live sensor with the driver's own
// scanner: full revolutions to PCD/PLY/CSV files or JSON summary lines, or an `info` report on
// the stream (model, return mode, rpm, packets, losses, time source, damage).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "capture_reader.hpp"
#include "cloud_writers.hpp"
#include "zeus/hal/cli_tool.hpp"
#include "zeus/lidar/calibration.hpp"
#include "zeus/lidar/packet_source.hpp"

namespace {

using namespace zeus::lidar;
namespace fs = std::filesystem;
using zeus::hal::cli::stop_flag;
using zeus::hal::cli::stop_requested;

constexpr const char* kExamples = R"(Examples:
  zeus-lidar info drive.pcap
  zeus-lidar decode drive.pcap --format pcd --output-dir clouds/   # clouds/drive_000000.pcd ...
  zeus-lidar decode drive.pcap --format json | jq .points
  zeus-lidar decode hdl64.pcap --calibration db.xml --format ply --output-dir out/
  zeus-lidar decode udp:2368 --format pcd --revolutions 10 --output-dir live/
INPUT is a pcap file (Ethernet, Linux cooked SLL/SLL2, raw IPv4), pcap:FILE?options, or a live
udp:PORT / udp:HOST:PORT (see the LIDAR source URIs in docs/lidar.md).
Exit status: 0 ok, 1 data errors (unreadable or damaged input, rejected packets), 2 usage errors.
)";

// The source URI of what the user typed: a path is a capture, udp:PORT a local port.
std::string source_uri(const std::string& input) {
  if (input.rfind("pcap:", 0) == 0) return input;
  if (input.rfind("udp:", 0) == 0) {
    const std::string rest = input.substr(4);
    const bool port_only =
        !rest.empty() && rest.find_first_not_of("0123456789") == std::string::npos;
    return port_only ? "udp::" + rest : input;
  }
  return "pcap:" + input;
}

struct Options {
  std::string input;
  std::string calibration;
  std::string model;
  double cut_azimuth_deg = 0.0;
  std::uint64_t revolutions = 0;
};

ScannerConfig scanner_config(const Options& o) {
  ScannerConfig config;
  if (!o.model.empty()) config.model = parse_model(o.model);  // validated by the CLI check
  if (!o.calibration.empty()) config.calibration = load_calibration(o.calibration);
  config.cut_azimuth_deg = o.cut_azimuth_deg;
  return config;
}

// Problems the stream had, on stderr; true if there were any.
bool report_problems(const std::string& input, const tool::StreamSummary& s) {
  bool bad = false;
  if (!s.damage.empty()) {
    std::cerr << s.damage << "\n";
    bad = true;
  }
  if (s.stats.rejected != 0) {
    std::cerr << input << ": " << s.stats.rejected
              << " packet(s) rejected; last: " << s.stats.last_error << "\n";
    bad = true;
  }
  if (s.stats.data_packets == 0 && s.stats.rejected == 0 && !stop_requested()) {
    std::cerr << input << ": no Velodyne data packet found\n";
    bad = true;
  }
  return bad;
}

int cmd_decode(const Options& o, tool::CloudFormat format, const fs::path& output_dir) {
  const std::string uri = source_uri(o.input);
  std::string stem = "lidar";
  if (uri.rfind("pcap:", 0) == 0) stem = fs::path(parse_source_uri(uri).rest).stem().string();
  if (format != tool::CloudFormat::kJson) fs::create_directories(output_dir);
  const tool::StreamSummary s = tool::read_stream(
      uri, scanner_config(o), {o.revolutions, &stop_flag()}, [&](const PointCloud& c) {
        if (format == tool::CloudFormat::kJson) {
          std::cout << tool::cloud_summary(c).dump() << "\n";
          std::cout.flush();
          return;
        }
        char name[32];
        std::snprintf(name, sizeof name, "_%06llu", static_cast<unsigned long long>(c.sequence));
        tool::write_cloud(c, format, output_dir / (stem + name + tool::extension(format)));
      });
  return report_problems(o.input, s) ? 1 : 0;
}

int cmd_info(const Options& o, bool json) {
  const tool::StreamSummary s =
      tool::read_stream(source_uri(o.input), scanner_config(o), {o.revolutions, &stop_flag()}, {});
  const std::string model = s.model ? std::string(to_string(*s.model)) : "unknown";
  const std::string mode = s.return_mode ? std::string(to_string(*s.return_mode)) : "unknown";
  if (json) {
    std::cout << nlohmann::json{{"input", o.input},
                                {"model", model},
                                {"identity", s.identity},
                                {"return_mode", mode},
                                {"rpm", std::round(s.rpm * 10) / 10},
                                {"duration_s", s.duration_s},
                                {"data_packets", s.stats.data_packets},
                                {"position_packets", s.stats.position_packets},
                                {"rejected_packets", s.stats.rejected},
                                {"lost_packets", s.stats.lost_packets},
                                {"gaps", s.gaps},
                                {"revolutions", s.stats.clouds},
                                {"points", s.stats.points},
                                {"time_source", to_string(s.time_source)},
                                {"damage", s.damage}}
                     .dump()
              << "\n";
  } else {
    std::printf("input:            %s\n", o.input.c_str());
    std::printf("model:            %s (%s)\n", model.c_str(), s.identity.c_str());
    std::printf("return mode:      %s\n", mode.c_str());
    std::printf("rpm:              %.1f\n", s.rpm);
    std::printf("duration:         %.3f s\n", s.duration_s);
    std::printf("data packets:     %llu\n", static_cast<unsigned long long>(s.stats.data_packets));
    std::printf("position packets: %llu\n",
                static_cast<unsigned long long>(s.stats.position_packets));
    std::printf("rejected packets: %llu\n", static_cast<unsigned long long>(s.stats.rejected));
    std::printf("lost packets:     %llu in %llu gap(s)\n",
                static_cast<unsigned long long>(s.stats.lost_packets),
                static_cast<unsigned long long>(s.gaps));
    std::printf("revolutions:      %llu (%llu points)\n",
                static_cast<unsigned long long>(s.stats.clouds),
                static_cast<unsigned long long>(s.stats.points));
    std::printf("time source:      %s\n", to_string(s.time_source));
    if (!s.damage.empty()) std::printf("damage:           %s\n", s.damage.c_str());
  }
  std::cout.flush();
  return report_problems(o.input, s) ? 1 : 0;
}

void add_common(CLI::App* sub, Options& o) {
  sub->add_option("INPUT", o.input, "capture file, pcap:FILE?options, udp:PORT or udp:HOST:PORT")
      ->required();
  sub->add_option("--calibration", o.calibration, "db.xml or ROS yaml calibration")
      ->check(CLI::ExistingFile);
  sub->add_option("--model", o.model,
                  "vlp16, vlp32c, hdl32e, hdl64e_s2, hdl64e_s3 (default: "
                  "detected from the packets)")
      ->check([](const std::string& text) {
        return parse_model(text) ? std::string() : "unknown model '" + text + "'";
      });
  sub->add_option("--cut-azimuth", o.cut_azimuth_deg, "revolutions start at this azimuth, degrees")
      ->check(CLI::Range(0.0, 360.0));
  sub->add_option("--revolutions", o.revolutions, "stop after this many revolutions (0 = all)");
}

int run(int argc, char** argv) {
  CLI::App app{"zeus-lidar: decode Velodyne captures and live sensors"};
  zeus::hal::cli::describe(app, "zeus-lidar", ZEUS_VERSION, kExamples);
  app.require_subcommand(1);
  Options options;
  auto* dec = app.add_subcommand("decode", "each full revolution to a file or a JSON line");
  add_common(dec, options);
  tool::CloudFormat format = tool::CloudFormat::kPcd;
  const std::map<std::string, tool::CloudFormat> formats = {{"pcd", tool::CloudFormat::kPcd},
                                                            {"ply", tool::CloudFormat::kPly},
                                                            {"csv", tool::CloudFormat::kCsv},
                                                            {"json", tool::CloudFormat::kJson}};
  dec->add_option("--format", format,
                  "pcd, ply, csv (a file per revolution) or json (a summary "
                  "line per revolution on stdout)")
      ->required()
      ->transform(CLI::CheckedTransformer(formats, CLI::ignore_case));
  std::string output_dir = ".";
  dec->add_option("--output-dir", output_dir, "where the revolution files go (default: .)");
  auto* info = app.add_subcommand("info", "model, return mode, rpm, packets, losses, time source");
  add_common(info, options);
  bool json = false;
  info->add_flag("--json", json, "one JSON object instead of text");
  if (const auto status = zeus::hal::cli::parse(app, argc, argv)) return *status;
  zeus::hal::cli::stop_on_signals();
  try {
    if (dec->parsed()) return cmd_decode(options, format, output_dir);
    return cmd_info(options, json);
  } catch (const SourceError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const CalibrationError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return zeus::hal::cli::main_of("zeus-lidar", [&] { return run(argc, argv); });
}
