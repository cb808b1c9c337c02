#include "core/mcap_records.h"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>
#include <stdexcept>

namespace devre::mcap::detail {

Schema parse_schema(Cursor c) {
  Schema s;
  s.id = c.u16("schema id");
  s.name = c.str("schema name");
  s.encoding = c.str("schema encoding");
  Cursor d = c.sub32("schema data");
  s.data.assign(d.here(), d.here() + d.left());
  return s;
}

Channel parse_channel(Cursor c) {
  Channel ch;
  ch.id = c.u16("channel id");
  ch.schema_id = c.u16("channel schema_id");
  ch.topic = c.str("channel topic");
  ch.message_encoding = c.str("channel message_encoding");
  Cursor m = c.sub32("channel metadata");
  while (m.left() > 0) {
    std::string k = m.str("metadata key");
    ch.metadata[k] = m.str("metadata value");
  }
  return ch;
}

Message parse_message(Cursor c) {
  Message m;
  m.channel_id = c.u16("message channel_id");
  m.sequence = c.u32("message sequence");
  m.log_time_ns = c.u64("message log_time");
  m.publish_time_ns = c.u64("message publish_time");
  m.data = c.here();
  m.size = c.left();
  return m;
}

std::map<std::uint16_t, std::uint64_t> parse_u16_u64_map(Cursor m, const char* what) {
  std::map<std::uint16_t, std::uint64_t> out;
  while (m.left() > 0) {
    const std::uint16_t k = m.u16(what);
    out[k] = m.u64(what);
  }
  return out;
}

Statistics parse_statistics(Cursor c) {
  Statistics s;
  s.message_count = c.u64("statistics message_count");
  s.schema_count = c.u16("statistics schema_count");
  s.channel_count = c.u32("statistics channel_count");
  s.attachment_count = c.u32("statistics attachment_count");
  s.metadata_count = c.u32("statistics metadata_count");
  s.chunk_count = c.u32("statistics chunk_count");
  s.message_start_time_ns = c.u64("statistics message_start_time");
  s.message_end_time_ns = c.u64("statistics message_end_time");
  s.channel_message_counts = parse_u16_u64_map(c.sub32("statistics channel_message_counts"), "channel count");
  return s;
}

ChunkIndex parse_chunk_index(Cursor c) {
  ChunkIndex x;
  x.message_start_time_ns = c.u64("chunk index start");
  x.message_end_time_ns = c.u64("chunk index end");
  x.chunk_start_offset = c.u64("chunk index offset");
  x.chunk_length = c.u64("chunk index length");
  x.message_index_offsets = parse_u16_u64_map(c.sub32("chunk index message_index_offsets"), "message index offset");
  x.message_index_length = c.u64("chunk index message_index_length");
  x.compression = c.str("chunk index compression");
  x.compressed_size = c.u64("chunk index compressed_size");
  x.uncompressed_size = c.u64("chunk index uncompressed_size");
  return x;
}

// Decompresses into `out`, growing it with what really comes out (never to more than `expect`
// bytes), so that a chunk claiming a huge size costs nothing unless the data is really there.
void decompress(const std::string& compression, Cursor in, std::uint64_t expect, std::vector<std::uint8_t>& out) {
  out.clear();
  if (compression.empty()) {
    if (in.left() != expect) {
      throw std::runtime_error("uncompressed chunk holds " + std::to_string(in.left()) + " bytes, its header says " +
                               std::to_string(expect));
    }
    out.assign(in.here(), in.here() + in.left());
    return;
  }
  std::size_t produced = 0;
  auto grow = [&] {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(expect, std::max<std::uint64_t>(out.size() * 2, 64 << 10)));
    out.resize(std::max(want, out.size()));
  };
  if (compression == "zstd") {
    std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> ds(ZSTD_createDStream(), ZSTD_freeDStream);
    ZSTD_initDStream(ds.get());
    ZSTD_inBuffer src{in.here(), in.left(), 0};
    while (true) {
      if (produced == out.size()) {
        if (out.size() >= expect) {
          // Full: anything more is a size mismatch.
          std::uint8_t probe = 0;
          ZSTD_outBuffer o{&probe, 1, 0};
          const std::size_t r = ZSTD_decompressStream(ds.get(), &o, &src);
          if (ZSTD_isError(r) != 0U) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(r));
          if (o.pos != 0) throw std::runtime_error("zstd chunk holds more than its header's " + std::to_string(expect) + " bytes");
          if (r != 0) throw std::runtime_error("zstd chunk ends inside a frame");
          break;
        }
        grow();
      }
      ZSTD_outBuffer o{out.data() + produced, out.size() - produced, 0};
      const std::size_t r = ZSTD_decompressStream(ds.get(), &o, &src);
      if (ZSTD_isError(r) != 0U) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(r));
      produced += o.pos;
      if (r == 0 && src.pos == src.size) break;
      if (o.pos == 0 && src.pos == src.size && produced < out.size()) throw std::runtime_error("zstd chunk ends inside a frame");
    }
  } else if (compression == "lz4") {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION)) != 0U) throw std::runtime_error("lz4: no context");
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> dctx(raw, LZ4F_freeDecompressionContext);
    const std::uint8_t* src = in.here();
    std::size_t src_left = in.left();
    std::size_t hint = 1;
    while (hint != 0) {
      if (produced == out.size()) {
        if (out.size() >= expect) {
          std::uint8_t probe = 0;
          std::size_t one = 1;
          std::size_t consumed = src_left;
          hint = LZ4F_decompress(dctx.get(), &probe, &one, src, &consumed, nullptr);
          if (LZ4F_isError(hint) != 0U) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(hint));
          if (one != 0) throw std::runtime_error("lz4 chunk holds more than its header's " + std::to_string(expect) + " bytes");
          src += consumed;
          src_left -= consumed;
          if (hint != 0 && consumed == 0) throw std::runtime_error("lz4 chunk ends inside a frame");
          continue;
        }
        grow();
      }
      std::size_t dst_size = out.size() - produced;
      std::size_t consumed = src_left;
      hint = LZ4F_decompress(dctx.get(), out.data() + produced, &dst_size, src, &consumed, nullptr);
      if (LZ4F_isError(hint) != 0U) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(hint));
      produced += dst_size;
      src += consumed;
      src_left -= consumed;
      if (hint != 0 && src_left == 0 && dst_size == 0) throw std::runtime_error("lz4 chunk ends inside a frame");
    }
  } else {
    throw std::runtime_error("unknown compression '" + compression + "' (known: zstd, lz4, none)");
  }
  if (produced != expect) {
    throw std::runtime_error("chunk decompresses to " + std::to_string(produced) + " bytes, its header says " +
                             std::to_string(expect));
  }
  out.resize(produced);
}

}  // namespace devre::mcap::detail
