// zeus-gnss: decodes a receiver's byte stream (NMEA 0183, NovAtel OEM7 ASCII and binary, mixed)
// from a log file or a live transport into gpsd-style TPV JSON or NMEA.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tpv.hpp"
#include "zeus/gnss/decoder.hpp"
#include "zeus/hal/cli_tool.hpp"
#include "zeus/hal/progress.hpp"
#include "zeus/io/byte_stream.hpp"

namespace {

using namespace zeus::gnss;
using zeus::hal::cli::stop_requested;

constexpr const char* kExamples = R"(Examples:
  zeus-gnss decode drive.nmea --json > drive.tpv.jsonl
  zeus-gnss decode novatel.gps --nmea           # OEM7 binary/ASCII -> GGA + RMC
  zeus-gnss decode tcp:192.168.1.20:3001 --json   # until Ctrl-C
  zeus-gnss decode serial:/dev/ttyUSB0?baud=115200
INPUT is a file path or a transport URI (tcp:, serial:, udp:, file:, tcp-listen:, pty:).
Exit status: 0 ok, 1 data errors (unreadable input, damaged frames), 2 usage errors.
)";

bool is_uri(const std::string& input) {
  static const char* kSchemes[] = {"tcp:", "tcp-listen:", "serial:", "udp:", "file:", "pty:"};
  for (const char* s : kSchemes) {
    if (input.rfind(s, 0) == 0) return true;
  }
  return false;
}

struct Output {
  bool nmea = false;
  std::size_t epochs = 0;
  void operator()(const GnssFix& fix, const GnssVelocity* velocity) {
    ++epochs;
    if (nmea) {
      std::cout << tool::nmea_sentences(fix, velocity);
    } else {
      std::cout << tool::tpv_json(fix, velocity).dump() << "\n";
    }
  }
};

// Feeds a regular file (or a FIFO, a device) through read(2): errors carry errno's text.
int decode_file(const std::string& path, GnssDecoder& decoder, const GnssDecoder::Sink& sink) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    std::cerr << path << ": " << std::strerror(EISDIR) << "\n";
    return 1;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::cerr << path << ": cannot open: " << std::strerror(errno) << "\n";
    return 1;
  }
  zeus::hal::Progress progress(path);
  std::vector<std::uint8_t> buf(1 << 16);
  std::uintmax_t consumed = 0;
  int status = 0;
  while (!stop_requested()) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      progress.clear();
      std::cerr << path << ": read error: " << std::strerror(errno) << "\n";
      status = 1;
      break;
    }
    if (n == 0) break;
    consumed += static_cast<std::uintmax_t>(n);
    decoder.feed({buf.data(), static_cast<std::size_t>(n)}, 0, sink);
    progress.update(consumed);
  }
  ::close(fd);
  return status;
}

int decode_stream(const std::string& uri, GnssDecoder& decoder, const GnssDecoder::Sink& sink) {
  std::unique_ptr<zeus::io::ByteStream> stream;
  try {
    stream = zeus::io::open_stream(uri);
  } catch (const zeus::io::IoError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  std::vector<std::uint8_t> buf(1 << 16);
  while (!stop_requested()) {
    zeus::io::ReadResult r;
    try {
      r = stream->read(buf);
    } catch (const zeus::io::IoError& e) {
      std::cerr << e.what() << "\n";
      return 1;
    }
    if (r.status == zeus::io::ReadStatus::kData) {
      decoder.feed({buf.data(), r.bytes}, 0, sink);
      std::cout.flush();  // live: each epoch as it completes
    } else if (r.status == zeus::io::ReadStatus::kEndOfStream) {
      break;
    } else {
      stream->wait_readable(200);
    }
  }
  return 0;
}

int cmd_decode(const std::string& input, Output output) {
  GnssDecoder decoder;
  tool::TpvCollector collector([&](const GnssFix& f, const GnssVelocity* v) { output(f, v); });
  const GnssDecoder::Sink sink = [&](const GnssSample& s) { collector.add(s); };
  int status =
      is_uri(input) ? decode_stream(input, decoder, sink) : decode_file(input, decoder, sink);
  decoder.finish(sink);
  collector.flush();
  const DecoderStats& stats = decoder.stats();
  if (stats.error_total() != 0) {
    std::cerr << input << ": " << stats.error_total()
              << " damaged frame(s) or field(s); last: " << stats.last_error << "\n";
    status = 1;
  }
  if (stats.framer.frame_total() == 0 && status == 0) {
    std::cerr << input << ": no NMEA or OEM7 frame found\n";
    status = 1;
  }
  return status;
}

int run(int argc, char** argv) {
  CLI::App app{"zeus-gnss: decode NMEA 0183 and NovAtel OEM7 receiver data"};
  zeus::hal::cli::describe(app, "zeus-gnss", ZEUS_VERSION, kExamples);
  app.require_subcommand(1);
  std::string input;
  bool json = false;
  Output output;
  auto* dec = app.add_subcommand("decode", "one gpsd-style TPV JSON object (or NMEA) per epoch");
  dec->add_option("INPUT", input, "log file or transport URI")->required();
  auto* json_flag = dec->add_flag("--json", json, "TPV JSON lines (the default)");
  dec->add_flag("--nmea", output.nmea, "GGA and RMC sentences instead (e.g. OEM7 -> NMEA)")
      ->excludes(json_flag);
  if (const auto status = zeus::hal::cli::parse(app, argc, argv)) return *status;
  zeus::hal::cli::stop_on_signals();
  return cmd_decode(input, output);
}

}  // namespace

int main(int argc, char** argv) {
  return zeus::hal::cli::main_of("zeus-gnss", [&] { return run(argc, argv); });
}
