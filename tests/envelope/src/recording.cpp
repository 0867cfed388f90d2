#include "zeus/envelope/recording.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

constexpr std::uint32_t kErrorFlag = 0x20000000U;
constexpr std::uint32_t kExtendedMask = 0x1FFFFFFFU;

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

bool valid_fd_length(std::size_t n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

class LineParser {
 public:
  LineParser(std::string_view line, const std::string& source, int number)
      : line_(line), source_(source), number_(number) {}

  RecordedFrame parse() {
    RecordedFrame f;
    f.line = number_;
    skip_space();
    f.stamp_ns = stamp();
    skip_space();
    f.interface = token("an interface name");
    skip_space();
    frame(f);
    skip_space();
    if (i_ < line_.size()) {
      const std::string_view mark = line_.substr(i_);
      if (mark == "T") {
        f.direction = Direction::kTransmitted;
      } else if (mark == "R") {
        f.direction = Direction::kReceived;
      } else {
        fail("end of line or a direction T/R");
      }
    }
    return f;
  }

 private:
  [[noreturn]] void fail(std::string_view what) const {
    const std::string_view found = line_.substr(i_, std::min<std::size_t>(24, line_.size() - i_));
    throw InputError(fmt::format("{}:{}:{}: expected {}, found '{}'", source_, number_, i_ + 1,
                                 what, found.empty() ? std::string_view("end of line") : found));
  }
  void skip_space() {
    while (i_ < line_.size() && is_space(line_[i_])) ++i_;
  }
  char peek() const { return i_ < line_.size() ? line_[i_] : '\0'; }

  // "(seconds.fraction)" to integer nanoseconds, without going through a double.
  std::int64_t stamp() {
    if (peek() != '(') fail("'(' and a timestamp");
    ++i_;
    std::int64_t seconds = 0;
    std::size_t digits = 0;
    while (peek() >= '0' && peek() <= '9') {
      if (++digits > 12) fail("at most 12 digits of seconds");
      seconds = seconds * 10 + (peek() - '0');
      ++i_;
    }
    if (digits == 0) fail("seconds");
    if (peek() != '.') fail("'.' and the fraction of the second");
    ++i_;
    std::int64_t fraction = 0;
    std::size_t places = 0;
    while (peek() >= '0' && peek() <= '9') {
      if (++places > 9) fail("at most 9 decimals");
      fraction = fraction * 10 + (peek() - '0');
      ++i_;
    }
    if (places == 0) fail("the fraction of the second");
    for (std::size_t k = places; k < 9; ++k) fraction *= 10;
    if (peek() != ')') fail("')' after the timestamp");
    ++i_;
    return seconds * 1'000'000'000 + fraction;
  }

  std::string token(std::string_view what) {
    const std::size_t start = i_;
    while (i_ < line_.size() && !is_space(line_[i_])) ++i_;
    if (i_ == start) fail(what);
    return std::string(line_.substr(start, i_ - start));
  }

  void frame(RecordedFrame& f) {
    const std::size_t start = i_;
    std::uint32_t id = 0;
    while (hex(peek()) >= 0) {
      if (i_ - start >= 8) fail("at most 8 hex digits of CAN id");
      id = (id << 4) | static_cast<std::uint32_t>(hex(peek()));
      ++i_;
    }
    const std::size_t digits = i_ - start;
    if (digits != 3 && digits != 8) {
      i_ = start;
      fail("a CAN id of 3 (standard) or 8 (extended) hex digits");
    }
    if (peek() != '#') fail("'#' after the CAN id");
    ++i_;
    if (digits == 3) {
      if (id > 0x7FF) {
        i_ = start;
        fail("a standard id up to 7FF");
      }
    } else if ((id & kErrorFlag) != 0) {
      f.error = true;
      id &= kExtendedMask;
    } else {
      if (id > kExtendedMask) {
        i_ = start;
        fail("an extended id up to 1FFFFFFF");
      }
      f.extended = true;
    }
    f.id = id;
    std::size_t max_length = 8;
    if (peek() == '#') {
      ++i_;
      const int flags = hex(peek());
      if (flags < 0) fail("a CAN FD flags hex digit after '##'");
      ++i_;
      f.fd = true;
      f.fd_flags = static_cast<std::uint8_t>(flags);
      max_length = 64;
    } else if (peek() == 'R' || peek() == 'r') {
      ++i_;
      f.remote = true;
      if (peek() >= '0' && peek() <= '8') {
        f.length = static_cast<std::uint8_t>(peek() - '0');
        ++i_;
      }
      return;
    }
    std::size_t n = 0;
    while (i_ < line_.size() && !is_space(line_[i_])) {
      if (line_[i_] == '.') {  // candump allows dots between bytes
        ++i_;
        continue;
      }
      const int hi = hex(line_[i_]);
      const int lo = i_ + 1 < line_.size() ? hex(line_[i_ + 1]) : -1;
      if (hi < 0 || lo < 0) fail("two hex digits per data byte");
      if (n >= max_length) fail(f.fd ? "at most 64 data bytes" : "at most 8 data bytes");
      f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
      i_ += 2;
    }
    if (f.fd && !valid_fd_length(n)) fail("a CAN FD length (0-8, 12, 16, 20, 24, 32, 48, 64)");
    f.length = static_cast<std::uint8_t>(n);
  }

  std::string_view line_;
  const std::string& source_;
  int number_;
  std::size_t i_ = 0;
};

bool skippable(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  return i == line.size() || line[i] == '#';
}

}  // namespace

Recording parse_recording(std::string_view text, const std::string& source) {
  Recording recording;
  recording.source = source;
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++number;
    if (line.ends_with('\r')) line.remove_suffix(1);
    if (skippable(line)) continue;
    recording.frames.push_back(LineParser(line, source, number).parse());
  }
  return recording;
}

Recording read_recording(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the recording", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_recording(text.str(), path.string());
}

std::string format_frame(const RecordedFrame& f) {
  std::string out = fmt::format("({}.{:06}) {} ", f.stamp_ns / 1'000'000'000,
                                (f.stamp_ns % 1'000'000'000) / 1000, f.interface);
  if (f.error) {
    out += fmt::format("{:08X}#", f.id | kErrorFlag);
  } else if (f.extended) {
    out += fmt::format("{:08X}#", f.id);
  } else {
    out += fmt::format("{:03X}#", f.id);
  }
  if (f.remote) {
    out += 'R';
    if (f.length != 0) out += static_cast<char>('0' + f.length);
  } else {
    if (f.fd) out += fmt::format("#{:X}", f.fd_flags);
    for (std::size_t i = 0; i < f.length; ++i) out += fmt::format("{:02X}", f.data[i]);
  }
  if (f.direction == Direction::kTransmitted) out += " T";
  if (f.direction == Direction::kReceived) out += " R";
  return out;
}

void write_recording(const std::filesystem::path& path, const Recording& recording) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw InputError(fmt::format("{}: cannot write the recording", path.string()));
  for (const auto& frame : recording.frames) out << format_frame(frame) << '\n';
}

}  // namespace zeus::envelope
