#pragma once
// MCAP files (https://mcap.dev/spec, major version 0), written and read by our own code: the
// recorder's container. No DDS here.
//
// What the writer produces, in order:
//   magic, Header, then per schema and channel (when first added) a Schema and a Channel record in
//   the data section, then Chunks (zstd, lz4 or none, with the CRC-32 of their uncompressed
//   records), each followed by one Message Index per channel it holds; at close: Data End (with
//   the data section's CRC), the summary (Schemas, Channels, Statistics, Chunk Indexes, grouped
//   by opcode), the Summary Offsets, Footer (summary CRC), magic.
// A chunk is closed when it holds `chunk_bytes` or when flush() is called; the recorder flushes at
// least once a second, so a file whose writer was killed is readable up to its last complete chunk
// and `recover` rebuilds its summary.
//
// The reader never trusts a length: every record, string, map and chunk is checked against the
// bytes that are there, a chunk's uncompressed size is bounded, CRCs are verified, and every
// problem is an McapError "FILE: offset N: what" (one line).

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace devre::mcap {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { kNone, kZstd, kLz4 };
// "", "zstd", "lz4" (the names the specification registers).
const char* to_string(Compression c);
// "none" or "" -> kNone, "zstd", "lz4"; nullopt otherwise.
std::optional<Compression> parse_compression(const std::string& name);

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A,
  kStatistics = 0x0B, kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::vector<std::uint8_t> data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

// CRC-32 (the specification's: zlib's polynomial), continued from `crc`.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

class Writer {
 public:
  struct Options {
    Compression compression = Compression::kZstd;
    std::size_t chunk_bytes = 1 << 20;  // close a chunk once its records reach this size
    int zstd_level = 1;                 // fast: the recorder must keep up with the bus
    std::string profile;                // Header.profile ("" : none of the registered ones)
    std::string library = "devre";
  };

  // Creates (truncates) `path` and writes the magic and Header. Throws McapError.
  Writer(const std::string& path, Options options);
  ~Writer();  // closes the file if close() was not called (exceptions swallowed)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns the new schema's id (1, 2, ...). Written to the data section at once.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::vector<std::uint8_t>& data);
  // Returns the new channel's id (0, 1, ...). Written to the data section at once.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  // Appends a message to the open chunk (closing it when full). Throws McapError on I/O errors.
  void write(const Message& message);
  // Closes the open chunk, if it holds anything, and hands the bytes to the OS.
  void flush();
  // Flush, then Data End, the summary and the Footer. Idempotent.
  void close();

  const Statistics& statistics() const { return stats_; }
  std::uint64_t bytes_written() const { return offset_; }
  const std::string& path() const { return path_; }

 private:
  void put(const std::uint8_t* data, std::size_t size);  // to the file, CRC and offset kept
  void put_record(std::uint8_t op, const std::vector<std::uint8_t>& body);
  void close_chunk();

  std::string path_;
  Options options_;
  std::FILE* file_ = nullptr;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
  std::uint64_t chunk_start_ns_ = 0;
  std::uint64_t chunk_end_ns_ = 0;
  std::vector<std::uint8_t> compressed_;
  void* zstd_ = nullptr;  // ZSTD_CCtx, reused for every chunk
};

// What a sequential read found.
struct FileInfo {
  std::uint64_t file_size = 0;
  std::string profile;
  std::string library;
  bool has_data_end = false;
  bool has_footer = false;   // Footer and trailing magic present and well formed
  bool has_summary = false;  // the footer points at a summary
  bool complete = false;     // Data End, summary with Statistics, Footer, trailing magic
  std::string incomplete_why;  // what was missing or where reading stopped ("" when complete)
  std::uint64_t readable_bytes = 0;  // end of the last complete record read
  std::uint64_t chunks = 0;
  std::uint64_t messages = 0;
  std::uint64_t compressed_bytes = 0;    // chunk records as stored
  std::uint64_t uncompressed_bytes = 0;  // chunk records uncompressed
  std::map<std::string, std::uint64_t> compressions;  // chunk count per compression
  std::optional<Statistics> statistics;  // from the summary, when there is one
  std::vector<ChunkIndex> chunk_indexes;  // from the summary
};

// Reads a file from the start, calling back for every schema, channel and message in file order
// (messages of one chunk in the order they were written). Index records are checked against the
// chunks they index. `strict`: any problem throws McapError; not strict (recover, info): reading
// stops at the first record that is incomplete or damaged, `info.incomplete_why` says where and
// why, and everything before it has been delivered. A callback may throw to stop the scan.
class Reader {
 public:
  struct Callbacks {
    std::function<void(const Schema&)> on_schema;
    std::function<void(const Channel&)> on_channel;
    std::function<void(const Message&)> on_message;  // data valid during the call only
  };
  struct Options {
    bool strict = true;
    bool verify_crc = true;
    std::uint64_t max_chunk_bytes = std::uint64_t{1} << 32;  // larger uncompressed chunks are refused
  };
  static FileInfo scan(const std::string& path, const Callbacks& callbacks, Options options);
  static FileInfo scan(const std::string& path, const Callbacks& callbacks) { return scan(path, callbacks, Options{}); }
};

// Rewrites what `in` holds up to its last complete chunk as a complete file `out` (same
// schemas, channels, messages and compression). Returns what was read from `in`.
FileInfo recover(const std::string& in, const std::string& out, Compression compression);

}  // namespace devre::mcap
