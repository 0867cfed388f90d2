#include "zeus/hal/mcap_writer.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

namespace zeus::hal {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Record opcodes of the MCAP specification.
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

// Little-endian primitives, strings and byte arrays as the specification lays them out.
template <class T>
void put(Bytes& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(value) >> (8 * i)));
}
void put_string(Bytes& out, std::string_view text) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
}
void put_bytes32(Bytes& out, std::span<const std::uint8_t> data) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(data.size()));
  out.insert(out.end(), data.begin(), data.end());
}
// A record: opcode, content length (u64), content.
void put_record(Bytes& out, Opcode opcode, const Bytes& content) {
  out.push_back(opcode);
  put<std::uint64_t>(out, content.size());
  out.insert(out.end(), content.begin(), content.end());
}

std::uint32_t crc_of(const Bytes& bytes, std::uint32_t crc = 0) {
  return static_cast<std::uint32_t>(crc32(crc, bytes.data(), static_cast<uInt>(bytes.size())));
}

// zstd's level 1 and lz4's default keep up with every sensor stream on one core's fraction.
Bytes compressed(McapCompression compression, const Bytes& in, const std::filesystem::path& path) {
  Bytes out;
  if (compression == McapCompression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 1);
    if (ZSTD_isError(n)) throw McapError(path.string() + ": zstd: " + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (compression == McapCompression::kLz4) {
    LZ4F_preferences_t preferences{};
    preferences.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &preferences));
    const std::size_t n =
        LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &preferences);
    if (LZ4F_isError(n)) throw McapError(path.string() + ": lz4: " + LZ4F_getErrorName(n));
    out.resize(n);
  }
  return out;
}

struct ChunkIndex {
  std::uint64_t start_ns, end_ns, offset, length;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  std::uint64_t index_length, compressed_size, uncompressed_size;
};

}  // namespace

std::string_view to_string(McapCompression compression) {
  switch (compression) {
    case McapCompression::kZstd:
      return "zstd";
    case McapCompression::kLz4:
      return "lz4";
    case McapCompression::kNone:
      break;
  }
  return "";
}

McapCompression parse_mcap_compression(std::string_view name) {
  if (name == "none") return McapCompression::kNone;
  if (name == "zstd") return McapCompression::kZstd;
  if (name == "lz4") return McapCompression::kLz4;
  throw McapError("compression '" + std::string(name) + "' is not known (none, zstd or lz4)");
}

struct McapWriter::State {
  std::filesystem::path path;
  McapOptions options;
  std::FILE* file = nullptr;
  std::uint64_t offset = 0;
  std::uint32_t data_crc = 0;  // of every byte before DataEnd, leading magic included
  bool closed = false;

  std::vector<Bytes> schemas, channels;  // whole records, for the summary
  std::uint16_t next_schema = 1, next_channel = 0;

  // The open chunk: its records and, per channel, (log time, offset in the records).
  Bytes chunk;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index;
  std::uint64_t chunk_start_ns = std::numeric_limits<std::uint64_t>::max(), chunk_end_ns = 0;
  std::vector<ChunkIndex> chunk_indexes;

  std::uint64_t message_count = 0;
  std::uint64_t start_ns = std::numeric_limits<std::uint64_t>::max(), end_ns = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel;

  void emit(const Bytes& bytes, bool data_section) {
    if (bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size())
      throw McapError(path.string() + ": write failed: " + std::strerror(errno));
    if (data_section) data_crc = crc_of(bytes, data_crc);
    offset += bytes.size();
  }

  void flush_chunk() {
    if (chunk.empty()) return;
    Bytes content;
    const bool has_messages = !chunk_index.empty();
    put<std::uint64_t>(content, has_messages ? chunk_start_ns : 0);
    put<std::uint64_t>(content, has_messages ? chunk_end_ns : 0);
    put<std::uint64_t>(content, chunk.size());   // uncompressed size
    put<std::uint32_t>(content, crc_of(chunk));  // of the uncompressed records
    put_string(content, to_string(options.compression));
    const Bytes packed = compressed(options.compression, chunk, path);
    const Bytes& records = options.compression == McapCompression::kNone ? chunk : packed;
    put<std::uint64_t>(content, records.size());
    content.insert(content.end(), records.begin(), records.end());
    Bytes record;
    put_record(record, kChunk, content);
    ChunkIndex index{has_messages ? chunk_start_ns : 0,
                     has_messages ? chunk_end_ns : 0,
                     offset,
                     record.size(),
                     {},
                     0,
                     records.size(),
                     chunk.size()};
    emit(record, true);
    const std::uint64_t indexes_start = offset;
    for (const auto& [channel, entries] : chunk_index) {
      Bytes index_content;
      put<std::uint16_t>(index_content, channel);
      put<std::uint32_t>(index_content, static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [time, at] : entries) {
        put<std::uint64_t>(index_content, time);
        put<std::uint64_t>(index_content, at);
      }
      Bytes index_record;
      put_record(index_record, kMessageIndex, index_content);
      index.index_offsets[channel] = offset;
      emit(index_record, true);
    }
    index.index_length = offset - indexes_start;
    chunk_indexes.push_back(std::move(index));
    chunk.clear();
    chunk_index.clear();
    chunk_start_ns = std::numeric_limits<std::uint64_t>::max();
    chunk_end_ns = 0;
  }

  void write_summary() {
    const std::uint64_t summary_start = offset;
    Bytes summary;
    std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;
    const auto group = [&](Opcode opcode, const std::vector<Bytes>& records) {
      if (records.empty()) return;
      const std::uint64_t start = summary_start + summary.size();
      for (const Bytes& r : records) summary.insert(summary.end(), r.begin(), r.end());
      groups.emplace_back(opcode, start, summary_start + summary.size() - start);
    };
    group(kSchema, schemas);
    group(kChannel, channels);
    Bytes stats;
    put<std::uint64_t>(stats, message_count);
    put<std::uint16_t>(stats, static_cast<std::uint16_t>(schemas.size()));
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(channels.size()));
    put<std::uint32_t>(stats, 0);  // attachments
    put<std::uint32_t>(stats, 0);  // metadata
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(chunk_indexes.size()));
    put<std::uint64_t>(stats, message_count ? start_ns : 0);
    put<std::uint64_t>(stats, message_count ? end_ns : 0);
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(per_channel.size() * 10));
    for (const auto& [channel, count] : per_channel) {
      put<std::uint16_t>(stats, channel);
      put<std::uint64_t>(stats, count);
    }
    Bytes stats_record;
    put_record(stats_record, kStatistics, stats);
    group(kStatistics, {stats_record});
    std::vector<Bytes> indexes;
    for (const ChunkIndex& c : chunk_indexes) {
      Bytes content;
      put<std::uint64_t>(content, c.start_ns);
      put<std::uint64_t>(content, c.end_ns);
      put<std::uint64_t>(content, c.offset);
      put<std::uint64_t>(content, c.length);
      put<std::uint32_t>(content, static_cast<std::uint32_t>(c.index_offsets.size() * 10));
      for (const auto& [channel, at] : c.index_offsets) {
        put<std::uint16_t>(content, channel);
        put<std::uint64_t>(content, at);
      }
      put<std::uint64_t>(content, c.index_length);
      put_string(content, to_string(options.compression));
      put<std::uint64_t>(content, c.compressed_size);
      put<std::uint64_t>(content, c.uncompressed_size);
      Bytes record;
      put_record(record, kChunkIndex, content);
      indexes.push_back(std::move(record));
    }
    group(kChunkIndex, indexes);

    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& [opcode, start, length] : groups) {
      Bytes content;
      content.push_back(opcode);
      put<std::uint64_t>(content, start);
      put<std::uint64_t>(content, length);
      put_record(summary, kSummaryOffset, content);
    }
    // The footer's CRC covers the summary, its offsets and the footer up to the CRC itself.
    Bytes footer;
    footer.push_back(kFooter);
    put<std::uint64_t>(footer, 8 + 8 + 4);
    put<std::uint64_t>(footer, summary_start);
    put<std::uint64_t>(footer, summary_offset_start);
    const std::uint32_t summary_crc = crc_of(footer, crc_of(summary));
    put<std::uint32_t>(footer, summary_crc);
    emit(summary, false);
    emit(footer, false);
    emit(Bytes(std::begin(kMagic), std::end(kMagic)), false);
  }
};

McapWriter::McapWriter(const std::filesystem::path& path, McapOptions options)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = path;
  s.options = std::move(options);
  s.file = std::fopen(path.c_str(), "wb");
  if (!s.file) throw McapError(path.string() + ": cannot create: " + std::strerror(errno));
  s.emit(Bytes(std::begin(kMagic), std::end(kMagic)), true);
  Bytes header;
  put_string(header, s.options.profile);
  put_string(header, s.options.library);
  Bytes record;
  put_record(record, kHeader, header);
  s.emit(record, true);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const McapError&) {  // reported by an explicit close() only
  }
  if (state_->file) std::fclose(state_->file);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  State& s = *state_;
  const std::uint16_t id = s.next_schema++;
  Bytes content;
  put<std::uint16_t>(content, id);
  put_string(content, name);
  put_string(content, encoding);
  put_bytes32(content, {reinterpret_cast<const std::uint8_t*>(data.data()), data.size()});
  Bytes record;
  put_record(record, kSchema, content);
  s.chunk.insert(s.chunk.end(), record.begin(), record.end());  // before any message using it
  s.schemas.push_back(std::move(record));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  State& s = *state_;
  const std::uint16_t id = s.next_channel++;
  Bytes content;
  put<std::uint16_t>(content, id);
  put<std::uint16_t>(content, schema_id);
  put_string(content, topic);
  put_string(content, message_encoding);
  Bytes map;
  for (const auto& [key, value] : metadata) {
    put_string(map, key);
    put_string(map, value);
  }
  put<std::uint32_t>(content, static_cast<std::uint32_t>(map.size()));
  content.insert(content.end(), map.begin(), map.end());
  Bytes record;
  put_record(record, kChannel, content);
  s.chunk.insert(s.chunk.end(), record.begin(), record.end());
  s.channels.push_back(std::move(record));
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  State& s = *state_;
  if (s.closed) throw McapError(s.path.string() + ": write after close");
  if (channel_id >= s.next_channel)
    throw McapError(s.path.string() + ": no channel " + std::to_string(channel_id));
  s.chunk_index[channel_id].emplace_back(log_time_ns, s.chunk.size());
  s.chunk.push_back(kMessage);
  put<std::uint64_t>(s.chunk, 2 + 4 + 8 + 8 + data.size());
  put<std::uint16_t>(s.chunk, channel_id);
  put<std::uint32_t>(s.chunk, sequence);
  put<std::uint64_t>(s.chunk, log_time_ns);
  put<std::uint64_t>(s.chunk, publish_time_ns);
  s.chunk.insert(s.chunk.end(), data.begin(), data.end());
  s.chunk_start_ns = std::min(s.chunk_start_ns, log_time_ns);
  s.chunk_end_ns = std::max(s.chunk_end_ns, log_time_ns);
  s.start_ns = std::min(s.start_ns, log_time_ns);
  s.end_ns = std::max(s.end_ns, log_time_ns);
  ++s.message_count;
  ++s.per_channel[channel_id];
  if (s.chunk.size() >= s.options.chunk_bytes) s.flush_chunk();
}

void McapWriter::close() {
  State& s = *state_;
  if (s.closed) return;
  s.closed = true;
  s.flush_chunk();
  Bytes data_end;
  put<std::uint32_t>(data_end, s.data_crc);
  Bytes record;
  put_record(record, kDataEnd, data_end);
  s.emit(record, false);
  s.write_summary();
  if (std::fflush(s.file) != 0)
    throw McapError(s.path.string() + ": write failed: " + std::strerror(errno));
}

std::uint64_t McapWriter::bytes_written() const {
  return state_->offset + state_->chunk.size();
}
std::uint64_t McapWriter::messages() const {
  return state_->message_count;
}
const std::filesystem::path& McapWriter::path() const {
  return state_->path;
}

}  // namespace zeus::hal
