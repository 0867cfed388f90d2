#include "zeus/gnss/decoder.hpp"

#include "zeus/gnss/nmea.hpp"
#include "zeus/gnss/oem7.hpp"

namespace zeus::gnss {

GnssDecoder::GnssDecoder(DecoderOptions options) : framer_(options.framer), oem7_(options.oem7) {}

void GnssDecoder::feed(std::span<const std::uint8_t> bytes, std::int64_t stamp_ns,
                       const Sink& sink) {
  stamp_ns_ = stamp_ns;
  const Sink counting = [&](const GnssSample& s) {
    ++stats_.samples;
    if (sink) sink(s);
  };
  sink_ = &counting;
  framer_.feed(
      bytes, [this](const Frame& f) { on_frame(f); },
      [this](FrameError e, std::string_view context) {
        stats_.last_error = std::string(to_string(e)) + ": '" + std::string(context) + "'";
      });
  sink_ = nullptr;
}

void GnssDecoder::finish(const Sink& sink) {
  const Sink counting = [&](const GnssSample& s) {
    ++stats_.samples;
    if (sink) sink(s);
  };
  sink_ = &counting;
  framer_.finish([this](const Frame& f) { on_frame(f); },
                 [this](FrameError e, std::string_view context) {
                   stats_.last_error = std::string(to_string(e)) + " at end of input: '" +
                                       std::string(context) + "'";
                 });
  nmea_.flush(counting);
  sink_ = nullptr;
}

void GnssDecoder::finish() {
  finish(Sink{});
}

const DecoderStats& GnssDecoder::stats() const {
  stats_.framer = framer_.stats();
  return stats_;
}

void GnssDecoder::on_frame(const Frame& frame) {
  if (frame.kind == FrameKind::kNmea) {
    const auto r = nmea::decode(frame.text());
    switch (r.status) {
      case nmea::DecodeStatus::kDecoded:
        ++stats_.nmea_decoded;
        nmea_.add(r.sentence, stamp_ns_, *sink_);
        break;
      case nmea::DecodeStatus::kUnsupported:
        ++stats_.nmea_unsupported;
        break;
      case nmea::DecodeStatus::kError:
        ++stats_.nmea_field_errors;
        stats_.last_error = r.error.message;
        break;
    }
    return;
  }
  const auto r = oem7::decode(frame);
  switch (r.status) {
    case oem7::DecodeStatus::kDecoded:
      ++stats_.oem7_decoded;
      oem7_.add(r.message, stamp_ns_, *sink_);
      break;
    case oem7::DecodeStatus::kUnsupported:
      ++stats_.oem7_unsupported;
      break;
    case oem7::DecodeStatus::kError:
      ++stats_.oem7_field_errors;
      stats_.last_error = r.error;
      break;
  }
}

}  // namespace zeus::gnss
