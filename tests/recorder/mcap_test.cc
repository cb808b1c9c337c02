// The MCAP container on its own (no DDS): what is written is read back exactly, the index and
// summary agree with the data, and no damage to a file goes unnoticed or crashes the reader.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "recorder/mcap.h"

namespace devre::mcap {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("devre-mcap-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

struct Written {
  std::uint16_t channel;
  std::uint32_t seq;
  std::uint64_t log, pub;
  std::vector<std::uint8_t> data;
};

// Writes `n` messages over two channels with payloads of varying size; returns them.
std::vector<Written> write_file(const fs::path& path, Compression c, std::size_t n, std::size_t chunk_bytes,
                                bool close = true) {
  Writer::Options o;
  o.compression = c;
  o.chunk_bytes = chunk_bytes;
  o.library = "mcap_test";
  auto w = std::make_unique<Writer>(path.string(), o);
  const std::string idl = "module m { struct S { long long stamp_ns; }; };";
  const std::uint16_t schema = w->add_schema("m::S", "omgidl", std::vector<std::uint8_t>(idl.begin(), idl.end()));
  const std::uint16_t a = w->add_channel(schema, "a/topic", "cdr", {{"qos_profile", "sensor"}});
  const std::uint16_t b = w->add_channel(schema, "b/topic", "cdr", {});
  std::mt19937 rng(7);
  std::vector<Written> out;
  for (std::size_t i = 0; i < n; ++i) {
    Written m{i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i + 1), 1000 + i * 10, 990 + i * 10, {}};
    m.data.resize(1 + rng() % 200);
    // Runs of equal bytes, as in real samples (zeros, repeated values): both codecs compress them.
    for (std::size_t j = 0; j < m.data.size(); ++j) m.data[j] = static_cast<std::uint8_t>((i + j / 16) % 7);
    Message msg{m.channel, m.seq, m.log, m.pub, m.data.data(), m.data.size()};
    w->write(msg);
    out.push_back(std::move(m));
  }
  if (close) {
    w->close();
  } else {
    w->flush();
    w.release();  // as if the process died here: no Data End, no summary (the handle leaks on purpose)
  }
  return out;
}

std::vector<Written> read_all(const fs::path& path, FileInfo* info = nullptr, bool strict = true) {
  std::vector<Written> got;
  Reader::Callbacks cb;
  cb.on_message = [&](const Message& m) {
    got.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, {m.data, m.data + m.size}});
  };
  Reader::Options o;
  o.strict = strict;
  FileInfo i = Reader::scan(path.string(), cb, o);
  if (info != nullptr) *info = i;
  return got;
}

TEST(Mcap, Crc32IsTheStandardOne) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(check.data()), check.size()), 0xCBF43926u);
  // Continued in pieces gives the same.
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(crc32(p + 4, 5, crc32(p, 4)), 0xCBF43926u);
}

TEST(Mcap, WhatIsWrittenIsReadBackForEveryCompression) {
  for (Compression c : {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    SCOPED_TRACE(to_string(c));
    const fs::path path = temp(std::string("round-") + (to_string(c)[0] ? to_string(c) : "none") + ".mcap");
    const auto written = write_file(path, c, 3000, 16 << 10);
    FileInfo info;
    const auto got = read_all(path, &info);
    ASSERT_EQ(got.size(), written.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].channel, written[i].channel);
      EXPECT_EQ(got[i].seq, written[i].seq);
      EXPECT_EQ(got[i].log, written[i].log);
      EXPECT_EQ(got[i].pub, written[i].pub);
      ASSERT_EQ(got[i].data, written[i].data) << "message " << i;
    }
    EXPECT_TRUE(info.complete) << info.incomplete_why;
    EXPECT_TRUE(info.has_summary);
    ASSERT_TRUE(info.statistics.has_value());
    EXPECT_EQ(info.statistics->message_count, 3000u);
    EXPECT_EQ(info.statistics->channel_message_counts.at(0), 2000u);  // a/topic (channel 0): i % 3 != 0
    EXPECT_EQ(info.statistics->channel_message_counts.at(1), 1000u);
    EXPECT_EQ(info.statistics->message_start_time_ns, 1000u);
    EXPECT_EQ(info.statistics->message_end_time_ns, 1000u + 2999u * 10u);
    // 16 KiB chunks of ~300 KB of records: many chunks, each indexed.
    EXPECT_GT(info.chunks, 10u);
    EXPECT_EQ(info.chunk_indexes.size(), info.chunks);
    EXPECT_EQ(info.statistics->chunk_count, info.chunks);
    if (c != Compression::kNone) EXPECT_LT(info.compressed_bytes, info.uncompressed_bytes / 2);
    else EXPECT_EQ(info.compressed_bytes, info.uncompressed_bytes);
  }
}

TEST(Mcap, AnEmptyRecordingIsComplete) {
  const fs::path path = temp("empty.mcap");
  { Writer w(path.string(), {}); }  // closed by the destructor
  FileInfo info;
  EXPECT_TRUE(read_all(path, &info).empty());
  EXPECT_TRUE(info.complete) << info.incomplete_why;
  EXPECT_EQ(info.chunks, 0u);
}

// Every single-byte change anywhere in a file is caught by a CRC, a length, an index or the
// magic: the strict reader throws McapError and never crashes or returns altered data quietly.
TEST(Mcap, EveryFlippedByteIsDetected) {
  for (Compression c : {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    SCOPED_TRACE(to_string(c));
    const fs::path path = temp("flip.mcap");
    write_file(path, c, 40, 1 << 10);
    const auto good = bytes_of(path);
    ASSERT_GT(good.size(), 500u);
    const fs::path bad = temp("flipped.mcap");
    std::size_t undetected = 0;
    for (std::size_t at = 0; at < good.size(); ++at) {
      auto b = good;
      b[at] ^= 0x5A;
      write_bytes(bad, b);
      try {
        read_all(bad);
        ++undetected;
        ADD_FAILURE() << "a flipped byte at offset " << at << " of " << good.size() << " went unnoticed";
      } catch (const McapError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        EXPECT_EQ(what.rfind(bad.string(), 0), 0u) << "the error names the file: " << what;
      }
      if (undetected > 3) break;
    }
  }
}

TEST(Mcap, TruncationAtAnyLengthIsAnErrorInStrictModeAndKeepsWholeChunksOtherwise) {
  const fs::path path = temp("trunc.mcap");
  write_file(path, Compression::kZstd, 200, 2 << 10);
  const auto good = bytes_of(path);
  FileInfo full;
  read_all(path, &full);
  const fs::path cut = temp("cut.mcap");
  std::size_t last_count = 0;
  for (std::size_t len = 0; len < good.size(); len += 7) {
    write_bytes(cut, std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<long>(len)));
    EXPECT_THROW(read_all(cut), McapError) << "length " << len;
    if (len < 8) continue;  // not even the magic: refused whatever the mode
    FileInfo info;
    std::vector<Written> got;
    ASSERT_NO_THROW(got = read_all(cut, &info, /*strict=*/false)) << "length " << len;
    EXPECT_FALSE(info.complete);
    EXPECT_FALSE(info.incomplete_why.empty());
    // Whole chunks only, in order, growing with the length.
    EXPECT_GE(got.size(), last_count);
    last_count = got.size();
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].seq, i + 1);
  }
  EXPECT_EQ(last_count, 200u) << "once the last chunk is whole, a cut summary loses no message";
}

TEST(Mcap, HostileRecordsGiveOneLineErrors) {
  const fs::path path = temp("hostile-base.mcap");
  write_file(path, Compression::kZstd, 30, 1 << 20);
  const auto good = bytes_of(path);
  auto expect_error = [&](std::vector<std::uint8_t> b, const std::string& needle) {
    const fs::path p = temp("hostile.mcap");
    write_bytes(p, b);
    try {
      read_all(p);
      ADD_FAILURE() << "accepted; expected: " << needle;
    } catch (const McapError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  // Wrong magic.
  auto b = good;
  b[1] = 'X';
  expect_error(b, "not an MCAP file");
  // An absurd record length (the Header's): more than the file holds.
  b = good;
  for (int i = 0; i < 8; ++i) b[9 + i] = 0xFF;
  expect_error(b, "claims");
  // A chunk claiming a terabyte uncompressed: refused before anything is allocated.
  b = good;
  std::size_t chunk_at = 8;
  while (b[chunk_at] != kChunk) {
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(b[chunk_at + 1 + i]) << (8 * i);
    chunk_at += 9 + len;
  }
  const std::size_t usize_at = chunk_at + 9 + 16;
  for (int i = 0; i < 8; ++i) b[usize_at + i] = static_cast<std::uint8_t>((std::uint64_t{1} << 40) >> (8 * i));
  expect_error(b, "more than the limit");
  // Not MCAP at all, and nothing at all.
  expect_error(std::vector<std::uint8_t>(100, 'x'), "not an MCAP file");
  expect_error({}, "not an MCAP file");
}

TEST(Mcap, AKilledWriterLeavesItsFlushedChunksAndRecoverRebuildsTheRest) {
  const fs::path path = temp("killed.mcap");
  const auto written = write_file(path, Compression::kLz4, 500, 4 << 10, /*close=*/false);
  FileInfo info;
  const auto got = read_all(path, &info, /*strict=*/false);
  EXPECT_FALSE(info.complete);
  EXPECT_NE(info.incomplete_why.find("Data End"), std::string::npos) << info.incomplete_why;
  EXPECT_EQ(got.size(), 500u) << "flush() closed the last chunk";
  const fs::path fixed = temp("recovered.mcap");
  const FileInfo rin = recover(path.string(), fixed.string(), Compression::kZstd);
  EXPECT_EQ(rin.messages, 500u);
  FileInfo rout;
  const auto again = read_all(fixed, &rout);  // strict: a whole, valid file
  EXPECT_TRUE(rout.complete) << rout.incomplete_why;
  ASSERT_EQ(again.size(), written.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].data, written[i].data);
    EXPECT_EQ(again[i].log, written[i].log);
  }
}

}  // namespace
}  // namespace devre::mcap
