#pragma once
// Little-endian serialization of MCAP's field types, and a reader that checks every length
// against the bytes that are there. Internal to the MCAP code.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace devre::mcap {

struct Bytes {
  Bytes() = default;
  explicit Bytes(std::vector<std::uint8_t> reuse) : out(std::move(reuse)) {}
  std::vector<std::uint8_t> out;
  void u8(std::uint8_t v) { out.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  void raw(const std::uint8_t* p, std::size_t n) {
    if (n != 0) out.insert(out.end(), p, p + n);
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

// Thrown by Cursor; the reader turns it into an McapError with the file and offset.
class Truncated : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  std::size_t pos(const std::uint8_t* base) const { return static_cast<std::size_t>(p_ - base); }
  const std::uint8_t* here() const { return p_; }
  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(le(1, what)); }
  std::uint16_t u16(const char* what) { return static_cast<std::uint16_t>(le(2, what)); }
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(le(4, what)); }
  std::uint64_t u64(const char* what) { return le(8, what); }
  std::string str(const char* what) {
    const std::uint32_t n = u32(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  // A u32- or u64-prefixed byte field: returns a cursor over it and skips it.
  Cursor sub32(const char* what) { return take(u32(what), what); }
  Cursor sub64(const char* what) { return take(u64(what), what); }
  Cursor take(std::uint64_t n, const char* what) {
    need(n, what);
    Cursor c(p_, static_cast<std::size_t>(n));
    p_ += n;
    return c;
  }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > left()) {
      throw Truncated(std::string(what) + " needs " + std::to_string(n) + " bytes, the record has " +
                      std::to_string(left()) + " left");
    }
  }
  std::uint64_t le(int n, const char* what) {
    need(static_cast<std::uint64_t>(n), what);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[i]) << (8 * i);
    p_ += n;
    return v;
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace devre::mcap
