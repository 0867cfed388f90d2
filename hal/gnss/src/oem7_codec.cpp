#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "oem7_layouts.hpp"
#include "zeus/gnss/oem7.hpp"

namespace zeus::gnss::oem7 {
namespace {

using detail::EnumTable;
using detail::LayoutError;

constexpr std::size_t kLongHeaderBytes = 28;
constexpr std::size_t kShortHeaderBytes = 12;

struct NameId {
  std::uint16_t id;
  std::string_view name;
};
constexpr NameId kNames[] = {
    {kBestPos, "BESTPOS"},   {kBestVel, "BESTVEL"},   {kTime, "TIME"},
    {kInspva, "INSPVA"},     {kInspvas, "INSPVAS"},   {kBestUtm, "BESTUTM"},
    {kPsrdop2, "PSRDOP2"},   {kHeading2, "HEADING2"}, {kInspvax, "INSPVAX"},
    {kInsstdev, "INSSTDEV"}, {kCorrimus, "CORRIMUS"}, {kRxStatus, "RXSTATUS"},
};

std::uint16_t id_from_name(std::string_view name) {
  for (const auto& n : kNames) {
    if (n.name == name) return n.id;
  }
  return 0;
}

// ---- binary ----

class BinaryReader {
 public:
  static constexpr bool kReads = true;
  BinaryReader(std::span<const std::uint8_t> body, std::string_view log) : body_(body), log_(log) {}

  void u8(const char* what, std::uint8_t& v) { read(what, &v, 1); }
  void hex8(const char* what, std::uint8_t& v) { read(what, &v, 1); }
  void u16(const char* what, std::uint16_t& v) { read(what, &v, 2); }
  void u32(const char* what, std::uint32_t& v) { read(what, &v, 4); }
  void hex32(const char* what, std::uint32_t& v) { read(what, &v, 4); }
  void enumeration(const char* what, std::uint32_t& v, EnumTable) { read(what, &v, 4); }
  void f32(const char* what, float& v, int) {
    read(what, &v, 4);
    finite(what, v);
  }
  void f64(const char* what, double& v, int) {
    read(what, &v, 8);
    finite(what, v);
  }
  void chars(const char* what, std::array<char, 4>& v) { read(what, v.data(), 4); }
  [[noreturn]] void fail(const char* what, const char* why) {
    throw LayoutError(std::string(log_) + " field '" + what + "' " + why);
  }

 private:
  // Little-endian wire, little-endian host (x86-64, aarch64): a copy is the conversion.
  void read(const char* what, void* out, std::size_t n) {
    if (offset_ + n > body_.size()) {
      throw LayoutError(std::string(log_) + ": body is " + std::to_string(body_.size()) +
                        " bytes, too short for field '" + what + "' at offset " +
                        std::to_string(offset_));
    }
    std::memcpy(out, body_.data() + offset_, n);
    offset_ += n;
  }
  template <class F>
  void finite(const char* what, F v) {
    if (!std::isfinite(v)) fail(what, "is not a finite number");
  }
  std::span<const std::uint8_t> body_;
  std::string_view log_;
  std::size_t offset_ = 0;
};

class BinaryWriter {
 public:
  static constexpr bool kReads = false;
  std::vector<std::uint8_t> out;

  void u8(const char*, std::uint8_t& v) { put(&v, 1); }
  void hex8(const char*, std::uint8_t& v) { put(&v, 1); }
  void u16(const char*, std::uint16_t& v) { put(&v, 2); }
  void u32(const char*, std::uint32_t& v) { put(&v, 4); }
  void hex32(const char*, std::uint32_t& v) { put(&v, 4); }
  void enumeration(const char*, std::uint32_t& v, EnumTable) { put(&v, 4); }
  void f32(const char*, float& v, int) { put(&v, 4); }
  void f64(const char*, double& v, int) { put(&v, 8); }
  void chars(const char*, std::array<char, 4>& v) { put(v.data(), 4); }
  [[noreturn]] void fail(const char* what, const char* why) {
    throw LayoutError(std::string("encode field '") + what + "' " + why);
  }

 private:
  void put(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
};

// ---- ASCII ----

class AsciiReader {
 public:
  static constexpr bool kReads = true;
  AsciiReader(std::vector<std::string_view> fields, std::string_view log)
      : fields_(std::move(fields)), log_(log) {}

  void u8(const char* what, std::uint8_t& v) {
    v = static_cast<std::uint8_t>(integer(what, 10, 0xFF));
  }
  void hex8(const char* what, std::uint8_t& v) {
    v = static_cast<std::uint8_t>(integer(what, 16, 0xFF));
  }
  void u16(const char* what, std::uint16_t& v) {
    v = static_cast<std::uint16_t>(integer(what, 10, 0xFFFF));
  }
  void u32(const char* what, std::uint32_t& v) {
    v = static_cast<std::uint32_t>(integer(what, 10, 0xFFFFFFFF));
  }
  void hex32(const char* what, std::uint32_t& v) {
    v = static_cast<std::uint32_t>(integer(what, 16, 0xFFFFFFFF));
  }
  void enumeration(const char* what, std::uint32_t& v, EnumTable table) {
    const auto s = next(what);
    if (detail::enum_value(table, s, v)) return;
    if (parse_int(s, 10, v)) return;  // receivers print unknown values as numbers
    fail_at(what, s, "is not a known name");
  }
  void f32(const char* what, float& v, int) {
    const double d = real(what);
    v = static_cast<float>(d);
    if (!std::isfinite(v)) fail(what, "is out of float range");
  }
  void f64(const char* what, double& v, int) { v = real(what); }
  void chars(const char* what, std::array<char, 4>& v) {
    auto s = next(what);
    if (s.size() < 2 || s.front() != '"' || s.back() != '"')
      fail_at(what, s, "is not a quoted string");
    s = s.substr(1, s.size() - 2);
    v.fill('\0');
    std::memcpy(v.data(), s.data(), std::min<std::size_t>(s.size(), 4));
  }
  [[noreturn]] void fail(const char* what, const char* why) {
    throw LayoutError(std::string(log_) + " field '" + what + "' " + why);
  }
  void done() const {
    if (index_ != fields_.size()) {
      throw LayoutError(std::string(log_) + ": " + std::to_string(fields_.size()) +
                        " fields, layout has " + std::to_string(index_));
    }
  }

 private:
  template <class T>
  static bool parse_int(std::string_view s, int base, T& out) {
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out, base);
    return !s.empty() && ec == std::errc{} && ptr == s.data() + s.size();
  }
  std::string_view next(const char* what) {
    if (index_ >= fields_.size()) {
      throw LayoutError(std::string(log_) + ": only " + std::to_string(fields_.size()) +
                        " fields, missing '" + what + "'");
    }
    return fields_[index_++];
  }
  std::uint64_t integer(const char* what, int base, std::uint64_t max) {
    const auto s = next(what);
    std::uint64_t v = 0;
    if (!parse_int(s, base, v) || v > max) fail_at(what, s, "is not an unsigned integer in range");
    return v;
  }
  double real(const char* what) {
    const auto s = next(what);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v)) {
      fail_at(what, s, "is not a number");
    }
    return v;
  }
  [[noreturn]] void fail_at(const char* what, std::string_view s, const char* why) {
    throw LayoutError(std::string(log_) + " field " + std::to_string(index_) + " (" + what +
                      "): '" + std::string(s) + "' " + why);
  }
  std::vector<std::string_view> fields_;
  std::string_view log_;
  std::size_t index_ = 0;
};

class AsciiWriter {
 public:
  static constexpr bool kReads = false;
  std::string out;

  void u8(const char*, std::uint8_t& v) { field(std::to_string(v)); }
  void hex8(const char*, std::uint8_t& v) { printf_field("%02x", v); }
  void u16(const char*, std::uint16_t& v) { field(std::to_string(v)); }
  void u32(const char*, std::uint32_t& v) { field(std::to_string(v)); }
  void hex32(const char*, std::uint32_t& v) { printf_field("%08x", v); }
  void enumeration(const char*, std::uint32_t& v, EnumTable table) {
    const auto name = detail::enum_name(table, v);
    field(name.empty() ? std::to_string(v) : std::string(name));
  }
  void f32(const char*, float& v, int decimals) { real(static_cast<double>(v), decimals); }
  void f64(const char*, double& v, int decimals) { real(v, decimals); }
  void chars(const char*, std::array<char, 4>& v) {
    std::string quoted(1, '"');
    for (std::size_t i = 0; i < v.size() && v[i] != '\0'; ++i) {
      // Binary ids may hold any byte; ASCII must stay one printable, unambiguous line.
      const char c = v[i];
      const bool plain =
          c >= 0x20 && c <= 0x7E && c != '"' && c != '$' && c != '#' && c != '%' && c != '!';
      quoted.push_back(plain ? c : '?');
    }
    quoted.push_back('"');
    field(quoted);
  }
  [[noreturn]] void fail(const char* what, const char* why) {
    throw LayoutError(std::string("encode field '") + what + "' " + why);
  }

 private:
  void field(const std::string& s) {
    if (!first_) out += ',';
    first_ = false;
    out += s;
  }
  template <class T>
  void printf_field(const char* format, T v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, format, static_cast<unsigned>(v));
    field(buf);
  }
  void real(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    field(buf);
  }
  bool first_ = true;
};

template <class V>
void visit_body(V& v, Body& body) {
  std::visit([&](auto& m) { detail::layout(v, m); }, body);
}

bool make_body(std::uint16_t id, Body& body) {
  switch (id) {
    case kBestPos:
      body = BestPos{};
      return true;
    case kBestVel:
      body = BestVel{};
      return true;
    case kPsrdop2:
      body = Psrdop2{};
      return true;
    case kInspvax:
      body = Inspvax{};
      return true;
    case kInspva:
    case kInspvas:
      body = Inspva{};
      return true;
    case kInsstdev:
      body = Insstdev{};
      return true;
    case kCorrimus:
      body = Corrimus{};
      return true;
    case kHeading2:
      body = Heading2{};
      return true;
    case kTime:
      body = Time{};
      return true;
    default:
      return false;
  }
}

template <class T>
T get(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
void put(std::vector<std::uint8_t>& out, std::size_t at, T v) {
  std::memcpy(out.data() + at, &v, sizeof v);
}

std::vector<std::string_view> split_fields(std::string_view s) {
  std::vector<std::string_view> fields;
  bool quoted = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i < s.size() && s[i] == '"') quoted = !quoted;
    if (i == s.size() || (s[i] == ',' && !quoted)) {
      fields.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return fields;
}

void append_crc(std::vector<std::uint8_t>& frame) {
  const std::uint32_t crc = oem7_crc32(frame);
  for (int i = 0; i < 4; ++i) frame.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
}

std::string finish_ascii(std::string text) {
  char buf[16];
  std::snprintf(
      buf, sizeof buf, "*%08x\r\n",
      oem7_crc32({reinterpret_cast<const std::uint8_t*>(text.data()) + 1, text.size() - 1}));
  text.append(buf);
  return text;
}

std::string port_name(std::uint8_t port) {
  switch (port) {
    case 0x20:
      return "COM1";
    case 0x40:
      return "COM2";
    case 0x60:
      return "COM3";
    case 0xa0:
      return "USB1";
    case 0xc0:
      return "USB2";
    case 0xe0:
      return "USB3";
    default:
      return "COM1";
  }
}

std::uint8_t port_value(std::string_view name) {
  if (name.starts_with("COM2")) return 0x40;
  if (name.starts_with("COM3")) return 0x60;
  if (name.starts_with("USB1")) return 0xa0;
  if (name.starts_with("USB2")) return 0xc0;
  if (name.starts_with("USB3")) return 0xe0;
  return 0x20;
}

DecodeResult decode_binary(const Frame& frame) {
  DecodeResult r;
  const auto* p = frame.bytes.data();
  std::span<const std::uint8_t> body;
  Header& h = r.message.header;
  if (frame.kind == FrameKind::kOem7Binary) {
    const std::size_t header_bytes = p[3];
    h.message_id = get<std::uint16_t>(p + 4);
    h.message_type = p[6];
    h.port = p[7];
    const auto length = get<std::uint16_t>(p + 8);
    if (header_bytes >= kLongHeaderBytes) {
      h.sequence = get<std::uint16_t>(p + 10);
      h.idle_time = p[12];
      h.time_status = p[13];
      h.week = get<std::uint16_t>(p + 14);
      h.ms = get<std::uint32_t>(p + 16);
      h.receiver_status = get<std::uint32_t>(p + 20);
      h.reserved = get<std::uint16_t>(p + 24);
      h.sw_version = get<std::uint16_t>(p + 26);
    }
    body = frame.bytes.subspan(header_bytes, length);
  } else {
    h.message_id = get<std::uint16_t>(p + 4);
    h.week = get<std::uint16_t>(p + 6);
    h.ms = get<std::uint32_t>(p + 8);
    body = frame.bytes.subspan(kShortHeaderBytes, p[3]);
  }
  r.message_id = h.message_id;
  if (!make_body(h.message_id, r.message.body)) return r;
  const auto name = message_name(h.message_id);
  try {
    BinaryReader reader(body, name);
    visit_body(reader, r.message.body);
    r.status = DecodeStatus::kDecoded;
  } catch (const LayoutError& e) {
    r.status = DecodeStatus::kError;
    r.error = e.what();
  }
  return r;
}

DecodeResult decode_ascii(const Frame& frame) {
  DecodeResult r;
  const auto text = frame.text();
  const auto semicolon = text.find(';');
  const auto star = text.rfind('*');
  const auto header = split_fields(text.substr(1, semicolon - 1));
  const auto body = text.substr(semicolon + 1, star - semicolon - 1);
  auto name = header.empty() ? std::string_view{} : header[0];
  if (name.size() > 1 && name.back() == 'A') name.remove_suffix(1);
  Header& h = r.message.header;
  h.message_id = id_from_name(name);
  h.message_type = 0x20;  // ASCII
  r.message_id = h.message_id;
  if (h.message_id == 0 || !make_body(h.message_id, r.message.body)) return r;
  const std::string log(name);
  try {
    AsciiReader hr(std::vector<std::string_view>(header.begin() + 1, header.end()),
                   log + " header");
    double seconds = 0;
    if (frame.kind == FrameKind::kOem7Ascii) {
      // PORT,SEQUENCE,IDLE%,TIME_STATUS,WEEK,SECONDS,RX_STATUS,RESERVED,SW_VERSION
      if (header.size() != 10)
        throw LayoutError(log + ": header has " + std::to_string(header.size()) +
                          " fields, expected 10");
      h.port = port_value(header[1]);
      double idle = 0;
      std::uint32_t time_status = 0;
      AsciiReader rest(std::vector<std::string_view>(header.begin() + 2, header.end()),
                       log + " header");
      rest.u16("sequence", h.sequence);
      rest.f64("idle time", idle, 1);
      rest.enumeration("time status", time_status, detail::kTimeStatus);
      rest.u16("week", h.week);
      rest.f64("seconds", seconds, 3);
      rest.hex32("receiver status", h.receiver_status);
      std::uint32_t reserved = 0;
      rest.hex32("reserved", reserved);
      rest.u16("software version", h.sw_version);
      h.idle_time = static_cast<std::uint8_t>(std::lround(std::clamp(idle, 0.0, 100.0) * 2));
      h.time_status = static_cast<std::uint8_t>(time_status);
      h.reserved = static_cast<std::uint16_t>(reserved);
    } else {
      hr.u16("week", h.week);
      hr.f64("seconds", seconds, 3);
      hr.done();
    }
    if (seconds < 0 || seconds > 604800) throw LayoutError(log + " header: seconds out of range");
    h.ms = static_cast<std::uint32_t>(std::llround(seconds * 1000.0));
    AsciiReader reader(split_fields(body), log);
    visit_body(reader, r.message.body);
    reader.done();
    r.status = DecodeStatus::kDecoded;
  } catch (const LayoutError& e) {
    r.status = DecodeStatus::kError;
    r.error = e.what();
  }
  return r;
}

std::string ascii_body(const Message& message) {
  Body body = message.body;
  AsciiWriter w;
  visit_body(w, body);
  return w.out;
}

std::vector<std::uint8_t> binary_body(const Message& message) {
  Body body = message.body;
  BinaryWriter w;
  visit_body(w, body);
  return w.out;
}

std::uint16_t effective_id(const Message& message) {
  // INSPVA and INSPVAS share a body; the header id (when set) says which one was meant.
  const auto id = message_id(message.body);
  if (id == kInspva && message.header.message_id == kInspvas) return kInspvas;
  return id;
}

}  // namespace

std::uint16_t message_id(const Body& body) {
  static constexpr std::uint16_t kIds[] = {kBestPos,  kBestVel,  kPsrdop2,  kInspvax, kInspva,
                                           kInsstdev, kCorrimus, kHeading2, kTime};
  return kIds[body.index()];
}

std::string_view message_name(std::uint16_t id) {
  for (const auto& n : kNames) {
    if (n.id == id) return n.name;
  }
  return {};
}

DecodeResult decode(const Frame& frame) {
  switch (frame.kind) {
    case FrameKind::kOem7Binary:
    case FrameKind::kOem7ShortBinary:
      return decode_binary(frame);
    case FrameKind::kOem7Ascii:
    case FrameKind::kOem7ShortAscii:
      return decode_ascii(frame);
    case FrameKind::kNmea:
      break;
  }
  DecodeResult r;
  r.status = DecodeStatus::kError;
  r.error = "not an OEM7 frame";
  return r;
}

std::vector<std::uint8_t> encode_binary(const Message& message) {
  const auto body = binary_body(message);
  const Header& h = message.header;
  std::vector<std::uint8_t> frame(kLongHeaderBytes, 0);
  frame[0] = 0xAA;
  frame[1] = 0x44;
  frame[2] = 0x12;
  frame[3] = static_cast<std::uint8_t>(kLongHeaderBytes);
  put<std::uint16_t>(frame, 4, effective_id(message));
  frame[6] = static_cast<std::uint8_t>(h.message_type & 0x80);  // binary, keep response bit
  frame[7] = h.port;
  put<std::uint16_t>(frame, 8, static_cast<std::uint16_t>(body.size()));
  put<std::uint16_t>(frame, 10, h.sequence);
  frame[12] = h.idle_time;
  frame[13] = h.time_status;
  put<std::uint16_t>(frame, 14, h.week);
  put<std::uint32_t>(frame, 16, h.ms);
  put<std::uint32_t>(frame, 20, h.receiver_status);
  put<std::uint16_t>(frame, 24, h.reserved);
  put<std::uint16_t>(frame, 26, h.sw_version);
  frame.insert(frame.end(), body.begin(), body.end());
  append_crc(frame);
  return frame;
}

std::vector<std::uint8_t> encode_short_binary(const Message& message) {
  const auto body = binary_body(message);
  if (body.size() > 255) throw std::length_error("OEM7 short header body over 255 bytes");
  std::vector<std::uint8_t> frame(kShortHeaderBytes, 0);
  frame[0] = 0xAA;
  frame[1] = 0x44;
  frame[2] = 0x13;
  frame[3] = static_cast<std::uint8_t>(body.size());
  put<std::uint16_t>(frame, 4, effective_id(message));
  put<std::uint16_t>(frame, 6, message.header.week);
  put<std::uint32_t>(frame, 8, message.header.ms);
  frame.insert(frame.end(), body.begin(), body.end());
  append_crc(frame);
  return frame;
}

std::string encode_ascii(const Message& message) {
  const Header& h = message.header;
  const auto ts = detail::enum_name(detail::kTimeStatus, h.time_status);
  char header[192];
  std::snprintf(header, sizeof header, "#%sA,%s,%u,%.1f,%s,%u,%.3f,%08x,%04x,%u;",
                std::string(message_name(effective_id(message))).c_str(), port_name(h.port).c_str(),
                h.sequence, h.idle_time / 2.0, ts.empty() ? "UNKNOWN" : std::string(ts).c_str(),
                h.week, h.ms / 1000.0, h.receiver_status, h.reserved, h.sw_version);
  std::string text(header);
  text.append(ascii_body(message));
  return finish_ascii(std::move(text));
}

std::string encode_short_ascii(const Message& message) {
  char header[96];
  std::snprintf(header, sizeof header, "%%%sA,%u,%.3f;",
                std::string(message_name(effective_id(message))).c_str(), message.header.week,
                message.header.ms / 1000.0);
  std::string text(header);
  text.append(ascii_body(message));
  return finish_ascii(std::move(text));
}

}  // namespace zeus::gnss::oem7
