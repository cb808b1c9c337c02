// MCAP writer: see recorder/mcap.h for the layout it produces.

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "core/mcap_bytes.h"
#include "recorder/mcap.h"

namespace devre::mcap {

const char* to_string(Compression c) {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: break;
  }
  return "";
}

std::optional<Compression> parse_compression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return std::nullopt;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  // zlib takes an unsigned int length: feed it in pieces so that any size is right.
  while (size > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(size, std::numeric_limits<uInt>::max()));
    crc = static_cast<std::uint32_t>(::crc32(crc, data, n));
    data += n;
    size -= n;
  }
  return crc;
}

namespace {

// Map<uint16, uint64>: its byte length, then the pairs.
void put_map(Bytes& b, const std::map<std::uint16_t, std::uint64_t>& m) {
  b.u32(static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    b.u16(k);
    b.u64(v);
  }
}

void put_statistics(Bytes& b, const Statistics& s) {
  b.u64(s.message_count);
  b.u16(s.schema_count);
  b.u32(s.channel_count);
  b.u32(s.attachment_count);
  b.u32(s.metadata_count);
  b.u32(s.chunk_count);
  b.u64(s.message_start_time_ns);
  b.u64(s.message_end_time_ns);
  put_map(b, s.channel_message_counts);
}

void put_chunk_index(Bytes& b, const ChunkIndex& c) {
  b.u64(c.message_start_time_ns);
  b.u64(c.message_end_time_ns);
  b.u64(c.chunk_start_offset);
  b.u64(c.chunk_length);
  put_map(b, c.message_index_offsets);
  b.u64(c.message_index_length);
  b.str(c.compression);
  b.u64(c.compressed_size);
  b.u64(c.uncompressed_size);
}

Bytes schema_body(const Schema& s) {
  Bytes b;
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.u32(static_cast<std::uint32_t>(s.data.size()));
  b.raw(s.data.data(), s.data.size());
  return b;
}

Bytes channel_body(const Channel& c) {
  Bytes b;
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  Bytes map;
  for (const auto& [k, v] : c.metadata) {
    map.str(k);
    map.str(v);
  }
  b.u32(static_cast<std::uint32_t>(map.out.size()));
  b.raw(map.out.data(), map.out.size());
  return b;
}

}  // namespace

Writer::Writer(const std::string& path, Options options) : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw McapError(path + ": cannot create: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  put(kMagic, sizeof kMagic);
  Bytes header;
  header.str(options_.profile);
  header.str(options_.library);
  put_record(kHeader, header.out);
  chunk_.reserve(options_.chunk_bytes + (64 << 10));
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; close() explicitly to see the error.
  }
  if (file_ != nullptr) std::fclose(file_);
  if (zstd_ != nullptr) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

void Writer::put(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) throw McapError(path_ + ": write failed: " + std::strerror(errno));
  data_crc_ = crc32(data, size, data_crc_);
  offset_ += size;
}

void Writer::put_record(std::uint8_t op, const std::vector<std::uint8_t>& body) {
  Bytes head;
  head.u8(op);
  head.u64(body.size());
  put(head.out.data(), head.out.size());
  put(body.data(), body.size());
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::vector<std::uint8_t>& data) {
  if (closed_) throw McapError(path_ + ": add_schema after close");
  if (schemas_.size() >= 0xFFFE) throw McapError(path_ + ": too many schemas");
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  put_record(kSchema, schema_body(s).out);
  schemas_.push_back(std::move(s));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (closed_) throw McapError(path_ + ": add_channel after close");
  if (schema_id > schemas_.size()) throw McapError(path_ + ": channel " + topic + " names unknown schema " + std::to_string(schema_id));
  if (channels_.size() >= 0xFFFF) throw McapError(path_ + ": too many channels");
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  put_record(kChannel, channel_body(c).out);
  channels_.push_back(std::move(c));
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void Writer::write(const Message& m) {
  if (closed_) throw McapError(path_ + ": write after close");
  if (m.channel_id >= channels_.size()) throw McapError(path_ + ": message on unknown channel " + std::to_string(m.channel_id));
  if (chunk_message_index_.empty()) {
    chunk_start_ns_ = m.log_time_ns;
    chunk_end_ns_ = m.log_time_ns;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, m.log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, m.log_time_ns);
  chunk_message_index_[m.channel_id].emplace_back(m.log_time_ns, chunk_.size());
  Bytes b(std::move(chunk_));
  b.u8(kMessage);
  b.u64(2 + 4 + 8 + 8 + m.size);
  b.u16(m.channel_id);
  b.u32(m.sequence);
  b.u64(m.log_time_ns);
  b.u64(m.publish_time_ns);
  b.raw(m.data, m.size);
  chunk_ = std::move(b.out);
  if (stats_.message_count == 0) {
    stats_.message_start_time_ns = m.log_time_ns;
    stats_.message_end_time_ns = m.log_time_ns;
  }
  stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, m.log_time_ns);
  stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, m.log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[m.channel_id];
  if (chunk_.size() >= options_.chunk_bytes) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_message_index_.empty()) return;
  const std::uint32_t crc = crc32(chunk_.data(), chunk_.size());
  const std::uint8_t* records = chunk_.data();
  std::size_t records_size = chunk_.size();
  switch (options_.compression) {
    case Compression::kNone: break;
    case Compression::kZstd: {
      // One context for the file's life: a fresh one per chunk is a megabyte mapped and unmapped
      // every second, and the unmap stalls the recorder's other threads on the address space.
      if (zstd_ == nullptr) zstd_ = ZSTD_createCCtx();
      compressed_.resize(ZSTD_compressBound(chunk_.size()));
      const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(),
                                              chunk_.data(), chunk_.size(), options_.zstd_level);
      if (ZSTD_isError(n) != 0U) throw McapError(path_ + ": zstd: " + ZSTD_getErrorName(n));
      records = compressed_.data();
      records_size = n;
      break;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = chunk_.size();
      compressed_.resize(LZ4F_compressFrameBound(chunk_.size(), &prefs));
      const std::size_t n = LZ4F_compressFrame(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), &prefs);
      if (LZ4F_isError(n) != 0U) throw McapError(path_ + ": lz4: " + LZ4F_getErrorName(n));
      records = compressed_.data();
      records_size = n;
      break;
    }
  }
  ChunkIndex index;
  index.message_start_time_ns = chunk_start_ns_;
  index.message_end_time_ns = chunk_end_ns_;
  index.chunk_start_offset = offset_;
  index.compression = to_string(options_.compression);
  index.compressed_size = records_size;
  index.uncompressed_size = chunk_.size();
  Bytes head;
  head.u64(chunk_start_ns_);
  head.u64(chunk_end_ns_);
  head.u64(chunk_.size());
  head.u32(crc);
  head.str(index.compression);
  head.u64(records_size);
  Bytes prefix;
  prefix.u8(kChunk);
  prefix.u64(head.out.size() + records_size);
  put(prefix.out.data(), prefix.out.size());
  put(head.out.data(), head.out.size());
  put(records, records_size);
  index.chunk_length = offset_ - index.chunk_start_offset;
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_message_index_) {
    index.message_index_offsets[channel] = offset_;
    Bytes b;
    b.u16(channel);
    b.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      b.u64(t);
      b.u64(off);
    }
    put_record(kMessageIndex, b.out);
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_message_index_.clear();
}

void Writer::flush() {
  if (closed_) return;
  close_chunk();
  if (std::fflush(file_) != 0) throw McapError(path_ + ": write failed: " + std::strerror(errno));
}

void Writer::close() {
  if (closed_ || file_ == nullptr) return;
  close_chunk();
  closed_ = true;
  Bytes data_end;
  data_end.u32(data_crc_);
  put_record(kDataEnd, data_end.out);
  // The summary, grouped by opcode; its CRC runs from here through the footer's offsets.
  const std::uint64_t summary_start = offset_;
  data_crc_ = 0;
  struct Group {
    std::uint8_t op;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const std::function<void()>& body) {
    const std::uint64_t start = offset_;
    body();
    if (offset_ > start) groups.push_back({op, start, offset_ - start});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) put_record(kSchema, schema_body(s).out);
  });
  group(kChannel, [&] {
    for (const auto& c : channels_) put_record(kChannel, channel_body(c).out);
  });
  group(kStatistics, [&] {
    Bytes b;
    put_statistics(b, stats_);
    put_record(kStatistics, b.out);
  });
  group(kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      Bytes b;
      put_chunk_index(b, c);
      put_record(kChunkIndex, b.out);
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Bytes b;
    b.u8(g.op);
    b.u64(g.start);
    b.u64(g.length);
    put_record(kSummaryOffset, b.out);
  }
  Bytes footer_head;
  footer_head.u8(kFooter);
  footer_head.u64(20);
  footer_head.u64(summary_start);
  footer_head.u64(summary_offset_start);
  put(footer_head.out.data(), footer_head.out.size());
  Bytes crc;
  crc.u32(data_crc_);
  put(crc.out.data(), crc.out.size());
  put(kMagic, sizeof kMagic);
  if (std::fflush(file_) != 0) throw McapError(path_ + ": write failed: " + std::strerror(errno));
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw McapError(path_ + ": close failed: " + std::strerror(errno));
}

}  // namespace devre::mcap
