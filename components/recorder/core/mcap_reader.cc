// MCAP reader: a sequential scan that checks every length, CRC and index (see recorder/mcap.h).

#include <cerrno>
#include <cstring>
#include <memory>
#include <variant>

#include "core/mcap_bytes.h"
#include "core/mcap_records.h"
#include "recorder/mcap.h"

namespace devre::mcap {
namespace {

using namespace detail;  // NOLINT: the record parsers

// A problem with the file's content (not with a callback).
class Damaged : public std::runtime_error {
 public:
  Damaged(std::uint64_t at, const std::string& what) : std::runtime_error(what), offset(at) {}
  std::uint64_t offset;
};

std::string opname(std::uint8_t op) {
  static const char* const kNames[] = {"invalid", "Header", "Footer", "Schema", "Channel", "Message", "Chunk",
                                       "Message Index", "Chunk Index", "Attachment", "Attachment Index",
                                       "Statistics", "Metadata", "Metadata Index", "Summary Offset", "Data End"};
  if (op < sizeof kNames / sizeof kNames[0]) return kNames[op];
  char buf[16];
  std::snprintf(buf, sizeof buf, "op 0x%02X", op);
  return buf;
}

struct File {
  explicit File(const std::string& path) : f(std::fopen(path.c_str(), "rb")) {
    if (f == nullptr) throw McapError(path + ": cannot open: " + std::strerror(errno));
  }
  ~File() { std::fclose(f); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  std::FILE* f;
};


class Scanner {
 public:
  Scanner(const std::string& path, const Reader::Callbacks& cb, Reader::Options opt)
      : path_(path), cb_(cb), opt_(opt), file_(path) {}

  FileInfo run() {
    if (std::fseek(file_.f, 0, SEEK_END) != 0) throw McapError(path_ + ": cannot seek");
    const long end = std::ftell(file_.f);
    if (end < 0) throw McapError(path_ + ": cannot tell its size");
    info_.file_size = static_cast<std::uint64_t>(end);
    std::rewind(file_.f);
    std::uint8_t magic[8];
    if (info_.file_size < 8 || std::fread(magic, 1, 8, file_.f) != 8 || std::memcmp(magic, kMagic, 8) != 0) {
      throw McapError(path_ + ": not an MCAP file (wrong magic at offset 0)");
    }
    crc_ = crc32(magic, 8);
    offset_ = 8;
    info_.readable_bytes = 8;
    try {
      data_section();
      summary_section();
    } catch (const Damaged& e) {
      const std::string msg = path_ + ": offset " + std::to_string(e.offset) + ": " + e.what();
      if (opt_.strict) throw McapError(msg);
      info_.incomplete_why = msg;
    }
    info_.complete = info_.has_data_end && info_.has_footer && info_.statistics.has_value() && info_.incomplete_why.empty();
    if (!info_.complete && info_.incomplete_why.empty()) {
      info_.incomplete_why = !info_.has_data_end ? "no Data End record (the writer did not close the file)"
                             : !info_.has_footer ? "no Footer" : "no Statistics in the summary";
    }
    return std::move(info_);
  }

 private:
  // Reads the next record: false at a clean end of file. The body goes to body_.
  bool next(std::uint8_t& op) {
    if (offset_ == info_.file_size) return false;
    const std::uint64_t left = info_.file_size - offset_;
    if (left < 9) throw Damaged(offset_, "truncated record header (" + std::to_string(left) + " bytes left)");
    std::uint8_t head[9];
    if (std::fread(head, 1, 9, file_.f) != 9) throw Damaged(offset_, "read failed");
    op = head[0];
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(head[1 + i]) << (8 * i);
    if (op == 0) throw Damaged(offset_, "invalid opcode 0x00");
    if (len > left - 9) {
      throw Damaged(offset_, opname(op) + " record claims " + std::to_string(len) + " bytes, the file has " +
                                 std::to_string(left - 9) + " left (truncated or damaged)");
    }
    body_.resize(static_cast<std::size_t>(len));
    if (len > 0 && std::fread(body_.data(), 1, body_.size(), file_.f) != body_.size()) throw Damaged(offset_, "read failed");
    record_offset_ = offset_;
    crc_ = crc32(head, 9, crc_);
    crc_ = crc32(body_.data(), body_.size(), crc_);
    offset_ += 9 + len;
    return true;
  }

  template <typename F>
  auto parse(F&& f, std::uint8_t op) -> decltype(f(Cursor(nullptr, 0))) {
    try {
      return f(Cursor(body_.data(), body_.size()));
    } catch (const Truncated& e) {
      throw Damaged(record_offset_, opname(op) + ": " + e.what());
    }
  }

  void add_schema(const Schema& s, std::uint64_t at) {
    if (s.id == 0) return;  // invalid by the specification: ignored
    auto it = schemas_.find(s.id);
    if (it != schemas_.end()) {
      if (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data) {
        throw Damaged(at, "schema " + std::to_string(s.id) + " defined twice differently");
      }
      return;
    }
    schemas_[s.id] = s;
    if (cb_.on_schema) cb_.on_schema(s);
  }

  void add_channel(const Channel& c, std::uint64_t at) {
    if (c.schema_id != 0 && schemas_.count(c.schema_id) == 0) {
      throw Damaged(at, "channel " + std::to_string(c.id) + " (" + c.topic + ") names unknown schema " + std::to_string(c.schema_id));
    }
    auto it = channels_.find(c.id);
    if (it != channels_.end()) {
      if (it->second.topic != c.topic || it->second.schema_id != c.schema_id ||
          it->second.message_encoding != c.message_encoding || it->second.metadata != c.metadata) {
        throw Damaged(at, "channel " + std::to_string(c.id) + " defined twice differently");
      }
      return;
    }
    channels_[c.id] = c;
    if (cb_.on_channel) cb_.on_channel(c);
  }

  void check_message(const Message& m, std::uint64_t at, const std::map<std::uint16_t, Channel>* pending = nullptr) {
    if (channels_.count(m.channel_id) == 0 && (pending == nullptr || pending->count(m.channel_id) == 0)) {
      throw Damaged(at, "message on channel " + std::to_string(m.channel_id) + ", which no earlier Channel record defines");
    }
  }

  void deliver(const Message& m) {
    ++info_.messages;
    ++counts_[m.channel_id];
    if (cb_.on_message) cb_.on_message(m);
  }

  void chunk() {
    const std::uint64_t at = record_offset_;
    std::uint64_t start = 0, end = 0, usize = 0;
    std::uint32_t crc = 0;
    std::string compression;
    Cursor records(nullptr, 0);
    parse([&](Cursor c) {
      start = c.u64("chunk message_start_time");
      end = c.u64("chunk message_end_time");
      usize = c.u64("chunk uncompressed_size");
      crc = c.u32("chunk uncompressed_crc");
      compression = c.str("chunk compression");
      records = c.sub64("chunk records");
      return 0;
    }, kChunk);
    if (usize > opt_.max_chunk_bytes) {
      throw Damaged(at, "chunk claims " + std::to_string(usize) + " uncompressed bytes, more than the limit of " +
                            std::to_string(opt_.max_chunk_bytes));
    }
    try {
      decompress(compression, records, usize, chunk_data_);
    } catch (const std::runtime_error& e) {
      throw Damaged(at, std::string("chunk: ") + e.what());
    }
    if (opt_.verify_crc && crc != 0) {
      const std::uint32_t got = crc32(chunk_data_.data(), chunk_data_.size());
      if (got != crc) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "chunk CRC mismatch (stored %08x, computed %08x)", crc, got);
        throw Damaged(at, buf);
      }
    }
    // First check every record of the chunk, then deliver: a damaged chunk delivers nothing.
    using Item = std::variant<Schema, Channel, Message>;
    std::vector<Item> items;
    std::map<std::uint16_t, Channel> pending;
    last_chunk_index_.clear();
    std::uint64_t min_t = UINT64_MAX, max_t = 0;
    Cursor c(chunk_data_.data(), chunk_data_.size());
    try {
      while (c.left() > 0) {
        const std::size_t rec_at = c.pos(chunk_data_.data());
        const std::uint8_t op = c.u8("chunk record opcode");
        Cursor body = c.take(c.u64("chunk record length"), "chunk record");
        if (op == kSchema) {
          items.emplace_back(parse_schema(body));
        } else if (op == kChannel) {
          Channel ch = parse_channel(body);
          pending[ch.id] = ch;
          items.emplace_back(std::move(ch));
        } else if (op == kMessage) {
          Message m = parse_message(body);
          check_message(m, at, &pending);
          last_chunk_index_[m.channel_id].emplace_back(m.log_time_ns, rec_at);
          min_t = std::min(min_t, m.log_time_ns);
          max_t = std::max(max_t, m.log_time_ns);
          items.emplace_back(m);
        } else if (op == 0) {
          throw Damaged(at, "chunk holds a record with opcode 0x00 at " + std::to_string(rec_at));
        }  // other records in a chunk: not ours to read
      }
    } catch (const Truncated& e) {
      throw Damaged(at, std::string("chunk: ") + e.what());
    }
    if (!items.empty() && min_t != UINT64_MAX && (start != min_t || end != max_t)) {
      throw Damaged(at, "chunk's time range [" + std::to_string(start) + ", " + std::to_string(end) +
                            "] is not its messages' [" + std::to_string(min_t) + ", " + std::to_string(max_t) + "]");
    }
    for (auto& item : items) {
      if (auto* s = std::get_if<Schema>(&item)) add_schema(*s, at);
      else if (auto* ch = std::get_if<Channel>(&item)) add_channel(*ch, at);
      else deliver(std::get<Message>(item));
    }
    ++info_.chunks;
    ++info_.compressions[compression.empty() ? "none" : compression];
    info_.compressed_bytes += records.left();
    info_.uncompressed_bytes += usize;
    ChunkIndex seen;
    seen.message_start_time_ns = start;
    seen.message_end_time_ns = end;
    seen.chunk_start_offset = at;
    seen.chunk_length = offset_ - at;
    seen.compression = compression;
    seen.compressed_size = records.left();
    seen.uncompressed_size = usize;
    chunks_.push_back(seen);
  }

  void message_index() {
    const std::uint64_t at = record_offset_;
    std::uint16_t channel = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;
    parse([&](Cursor c) {
      channel = c.u16("message index channel_id");
      Cursor a = c.sub32("message index records");
      while (a.left() > 0) {
        const std::uint64_t t = a.u64("message index log_time");
        entries.emplace_back(t, a.u64("message index offset"));
      }
      return 0;
    }, kMessageIndex);
    if (chunks_.empty()) throw Damaged(at, "message index before any chunk");
    auto it = last_chunk_index_.find(channel);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> expect;
    if (it != last_chunk_index_.end()) expect = it->second;
    if (entries != expect) {
      throw Damaged(at, "message index of channel " + std::to_string(channel) + " lists " + std::to_string(entries.size()) +
                            " messages that do not match the " + std::to_string(expect.size()) + " of the chunk before it");
    }
    chunks_.back().message_index_offsets[channel] = at;
    chunks_.back().message_index_length += offset_ - at;
  }

  void data_section() {
    std::uint8_t op = 0;
    bool first = true;
    while (true) {
      const std::uint32_t crc_before = crc_;
      if (!next(op)) throw Damaged(offset_, "the file ends before its Data End record");
      if (first && op != kHeader) throw Damaged(record_offset_, "the first record is " + opname(op) + ", not a Header");
      first = false;
      switch (op) {
        case kHeader:
          parse([&](Cursor c) {
            info_.profile = c.str("header profile");
            info_.library = c.str("header library");
            return 0;
          }, op);
          break;
        case kSchema: add_schema(parse(parse_schema, op), record_offset_); break;
        case kChannel: add_channel(parse(parse_channel, op), record_offset_); break;
        case kMessage: {
          Message m = parse(parse_message, op);
          check_message(m, record_offset_);
          deliver(m);
          break;
        }
        case kChunk: chunk(); break;
        case kMessageIndex: message_index(); break;
        case kDataEnd: {
          const std::uint32_t stored = parse([](Cursor c) { return c.u32("data end crc"); }, op);
          if (opt_.verify_crc && stored != 0 && stored != crc_before) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "data section CRC mismatch (stored %08x, computed %08x)", stored, crc_before);
            throw Damaged(record_offset_, buf);
          }
          info_.has_data_end = true;
          info_.readable_bytes = offset_;
          return;
        }
        case kFooter: throw Damaged(record_offset_, "Footer before Data End");
        case kAttachment: case kMetadata: break;  // kept out of the recorder's concerns; skipped
        case kChunkIndex: case kStatistics: case kSummaryOffset: case kAttachmentIndex: case kMetadataIndex:
          throw Damaged(record_offset_, opname(op) + " record in the data section");
        default: break;  // private or future records
      }
      info_.readable_bytes = offset_;
    }
  }

  void summary_section() {
    const std::uint64_t summary_start = offset_;
    std::uint8_t op = 0;
    std::uint64_t first_offset_record = 0;
    std::optional<Statistics> stats;
    while (true) {
      const std::uint64_t at = offset_;
      if (offset_ + 8 == info_.file_size) throw Damaged(offset_, "no Footer before the trailing magic");
      if (!next(op)) throw Damaged(offset_, "the file ends without a Footer");
      if (op == kFooter) {
        std::uint64_t s_start = 0, s_off = 0;
        std::uint32_t stored = 0;
        parse([&](Cursor c) {
          s_start = c.u64("footer summary_start");
          s_off = c.u64("footer summary_offset_start");
          stored = c.u32("footer summary_crc");
          return 0;
        }, op);
        // The footer's CRC covers the summary up to its own crc field: read those bytes back.
        const std::uint32_t computed = summary_crc(summary_start, at);
        if (opt_.verify_crc && stored != 0 && stored != computed) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "summary CRC mismatch (stored %08x, computed %08x)", stored, computed);
          throw Damaged(at, buf);
        }
        const bool any_summary = at > summary_start;
        if (any_summary && s_start != summary_start) {
          throw Damaged(at, "footer's summary_start " + std::to_string(s_start) + " is not " + std::to_string(summary_start));
        }
        if (first_offset_record != 0 && s_off != first_offset_record) {
          throw Damaged(at, "footer's summary_offset_start " + std::to_string(s_off) + " is not " + std::to_string(first_offset_record));
        }
        std::uint8_t magic[8];
        if (info_.file_size - offset_ != 8 || std::fread(magic, 1, 8, file_.f) != 8 || std::memcmp(magic, kMagic, 8) != 0) {
          throw Damaged(offset_, "no trailing magic after the Footer");
        }
        info_.has_summary = any_summary;
        info_.has_footer = true;
        info_.readable_bytes = info_.file_size;
        break;
      }
      switch (op) {
        case kSchema: {
          Schema s = parse(parse_schema, op);
          auto it = schemas_.find(s.id);
          if (s.id != 0 && (it == schemas_.end() || it->second.data != s.data || it->second.name != s.name)) {
            throw Damaged(at, "summary schema " + std::to_string(s.id) + " is not the data section's");
          }
          break;
        }
        case kChannel: {
          Channel ch = parse(parse_channel, op);
          auto it = channels_.find(ch.id);
          if (it == channels_.end() || it->second.topic != ch.topic || it->second.schema_id != ch.schema_id) {
            throw Damaged(at, "summary channel " + std::to_string(ch.id) + " is not the data section's");
          }
          break;
        }
        case kStatistics: stats = parse(parse_statistics, op); break;
        case kChunkIndex: info_.chunk_indexes.push_back(parse(parse_chunk_index, op)); break;
        case kSummaryOffset:
          if (first_offset_record == 0) first_offset_record = at;
          parse([](Cursor c) {
            c.u8("summary offset opcode");
            c.u64("summary offset start");
            c.u64("summary offset length");
            return 0;
          }, op);
          break;
        case kAttachmentIndex: case kMetadataIndex: break;
        case kMessage: case kChunk: case kMessageIndex: case kHeader: case kDataEnd:
          throw Damaged(at, opname(op) + " record in the summary section");
        default: break;
      }
    }
    // The summary must agree with the data it summarises.
    if (stats) {
      if (stats->message_count != info_.messages) {
        throw Damaged(summary_start, "statistics count " + std::to_string(stats->message_count) + " messages, the file holds " +
                                         std::to_string(info_.messages));
      }
      if (stats->chunk_count != info_.chunks) {
        throw Damaged(summary_start, "statistics count " + std::to_string(stats->chunk_count) + " chunks, the file holds " +
                                         std::to_string(info_.chunks));
      }
      if (!stats->channel_message_counts.empty()) {
        for (const auto& [id, n] : counts_) {
          auto it = stats->channel_message_counts.find(id);
          if (it == stats->channel_message_counts.end() || it->second != n) {
            throw Damaged(summary_start, "statistics of channel " + std::to_string(id) + " disagree with its " +
                                             std::to_string(n) + " messages");
          }
        }
      }
    }
    if (!info_.chunk_indexes.empty()) {
      if (info_.chunk_indexes.size() != chunks_.size()) {
        throw Damaged(summary_start, std::to_string(info_.chunk_indexes.size()) + " chunk indexes for " +
                                         std::to_string(chunks_.size()) + " chunks");
      }
      for (std::size_t i = 0; i < chunks_.size(); ++i) {
        const ChunkIndex& a = info_.chunk_indexes[i];
        const ChunkIndex& b = chunks_[i];
        if (a.chunk_start_offset != b.chunk_start_offset || a.chunk_length != b.chunk_length ||
            a.compressed_size != b.compressed_size || a.uncompressed_size != b.uncompressed_size ||
            a.compression != b.compression || a.message_start_time_ns != b.message_start_time_ns ||
            a.message_end_time_ns != b.message_end_time_ns || a.message_index_offsets != b.message_index_offsets ||
            a.message_index_length != b.message_index_length) {
          throw Damaged(summary_start, "chunk index " + std::to_string(i) + " does not describe the chunk at offset " +
                                           std::to_string(b.chunk_start_offset));
        }
      }
    }
    info_.statistics = stats;
  }

  // CRC of the bytes [summary_start, footer + 9 + 16), read back from the file.
  std::uint32_t summary_crc(std::uint64_t summary_start, std::uint64_t footer_at) {
    const long keep = std::ftell(file_.f);
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(footer_at + 9 + 16 - summary_start));
    std::fseek(file_.f, static_cast<long>(summary_start), SEEK_SET);
    const std::size_t got = std::fread(buf.data(), 1, buf.size(), file_.f);
    std::fseek(file_.f, keep, SEEK_SET);
    if (got != buf.size()) throw Damaged(summary_start, "read failed");
    return crc32(buf.data(), buf.size());
  }

  std::string path_;
  const Reader::Callbacks& cb_;
  Reader::Options opt_;
  File file_;
  FileInfo info_;
  std::uint64_t offset_ = 0;
  std::uint64_t record_offset_ = 0;
  std::uint32_t crc_ = 0;
  std::vector<std::uint8_t> body_;
  std::vector<std::uint8_t> chunk_data_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> last_chunk_index_;
  std::vector<ChunkIndex> chunks_;
};

}  // namespace

FileInfo Reader::scan(const std::string& path, const Callbacks& callbacks, Options options) {
  Scanner s(path, callbacks, options);
  return s.run();
}

FileInfo recover(const std::string& in, const std::string& out, Compression compression) {
  Writer::Options wo;
  wo.compression = compression;
  Writer w(out, wo);
  std::map<std::uint16_t, std::uint16_t> schema_ids;   // in -> out
  std::map<std::uint16_t, std::uint16_t> channel_ids;  // in -> out
  Reader::Callbacks cb;
  cb.on_schema = [&](const Schema& s) { schema_ids[s.id] = w.add_schema(s.name, s.encoding, s.data); };
  cb.on_channel = [&](const Channel& c) {
    const std::uint16_t schema = c.schema_id == 0 ? 0 : schema_ids.at(c.schema_id);
    channel_ids[c.id] = w.add_channel(schema, c.topic, c.message_encoding, c.metadata);
  };
  cb.on_message = [&](const Message& m) {
    Message copy = m;
    copy.channel_id = channel_ids.at(m.channel_id);
    w.write(copy);
  };
  Reader::Options ro;
  ro.strict = false;
  FileInfo info = Reader::scan(in, cb, ro);
  w.close();
  return info;
}

}  // namespace devre::mcap
