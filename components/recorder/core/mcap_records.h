#pragma once
// The MCAP reader's record parsers (core only, see recorder/mcap.h): each record's fields read from
// its bytes with every length checked, and a chunk's records decompressed.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/mcap_bytes.h"
#include "recorder/mcap.h"

namespace devre::mcap::detail {

Schema parse_schema(Cursor c);
Channel parse_channel(Cursor c);
Message parse_message(Cursor c);
std::map<std::uint16_t, std::uint64_t> parse_u16_u64_map(Cursor m, const char* what);
Statistics parse_statistics(Cursor c);
ChunkIndex parse_chunk_index(Cursor c);
void decompress(const std::string& compression, Cursor in, std::uint64_t expect, std::vector<std::uint8_t>& out);

}  // namespace devre::mcap::detail
