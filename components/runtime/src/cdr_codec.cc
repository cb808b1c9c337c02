// The CDR codec of the introspection (devre/runtime/introspect.h): plain CDR (little-endian,
// with the 4-byte encapsulation header) decoded into JSON against a parsed type and encoded back,
// and the readable text of a decoded sample.
#include "devre/runtime/introspect.h"

#include <cstring>
#include <limits>
#include <sstream>

namespace devre::introspect {

// ---------------------------------------------------------------------------------------------
// CDR decoder

namespace {

class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  void align(std::size_t n) {
    const std::size_t rel = pos_ - origin_;
    pos_ += (n - rel % n) % n;
  }
  template <typename T>
  T read(const std::string& field) {
    align(sizeof(T));
    need(sizeof(T), field);
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, data_ + pos_, sizeof(T));
    if (big_endian_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    return v;
  }
  std::string read_string(const std::string& field) {
    const std::uint32_t n = read<std::uint32_t>(field);
    need(n, field);
    std::size_t len = n;
    if (len > 0 && data_[pos_ + len - 1] == '\0') --len;
    std::string s(reinterpret_cast<const char*>(data_ + pos_), len);
    pos_ += n;
    return s;
  }
  void header() {
    need(4, "(encapsulation)");
    if (data_[0] != 0x00 || (data_[1] != 0x00 && data_[1] != 0x01)) {
      throw DecodeError("unsupported encapsulation 0x" + hex(data_[0]) + hex(data_[1]) + " (plain CDR expected)");
    }
    big_endian_ = data_[1] == 0x00;
    pos_ = origin_ = 4;
  }
  void need(std::size_t n, const std::string& field) const {
    if (pos_ + n > size_) {
      throw DecodeError("sample truncated at byte " + std::to_string(pos_) + " of " + std::to_string(size_) +
                        " while reading " + field);
    }
  }

 private:
  static std::string hex(std::uint8_t b) {
    const char* digits = "0123456789abcdef";
    return {digits[b >> 4], digits[b & 15]};
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::size_t origin_ = 0;
  bool big_endian_ = false;
};

nlohmann::ordered_json decode_value(const Type& t, Cursor& in, const std::string& field) {
  switch (t.kind) {
    case Kind::kBool: return in.read<std::uint8_t>(field) != 0;
    case Kind::kOctet: return in.read<std::uint8_t>(field);
    case Kind::kChar: return std::string(1, static_cast<char>(in.read<std::uint8_t>(field)));
    case Kind::kInt16: return in.read<std::int16_t>(field);
    case Kind::kUInt16: return in.read<std::uint16_t>(field);
    case Kind::kInt32: return in.read<std::int32_t>(field);
    case Kind::kUInt32: return in.read<std::uint32_t>(field);
    case Kind::kInt64: return in.read<std::int64_t>(field);
    case Kind::kUInt64: return in.read<std::uint64_t>(field);
    case Kind::kFloat: return in.read<float>(field);
    case Kind::kDouble: return in.read<double>(field);
    case Kind::kString: return in.read_string(field);
    case Kind::kEnum: {
      const std::uint32_t v = in.read<std::uint32_t>(field);
      if (v >= t.enumerators.size()) {
        throw DecodeError(field + ": enumerator " + std::to_string(v) + " out of range for " + t.name);
      }
      return t.enumerators[v];
    }
    case Kind::kStruct: {
      nlohmann::ordered_json obj = nlohmann::ordered_json::object();
      for (const auto& m : t.members) {
        obj[m.name] = decode_value(*m.type, in, field.empty() ? m.name : field + "." + m.name);
      }
      return obj;
    }
    case Kind::kSequence:
    case Kind::kArray: {
      std::size_t n = t.bound;
      if (t.kind == Kind::kSequence) {
        n = in.read<std::uint32_t>(field);
        if (t.bound != 0 && n > t.bound) {
          throw DecodeError(field + ": sequence length " + std::to_string(n) + " exceeds its bound " +
                            std::to_string(t.bound));
        }
        in.need(n == 0 ? 0 : 1, field);  // cheap guard against absurd lengths
      }
      nlohmann::ordered_json arr = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < n; ++i) arr.push_back(decode_value(*t.element, in, field + "[" + std::to_string(i) + "]"));
      return arr;
    }
  }
  throw DecodeError(field + ": unknown kind");
}

bool is_scalar_array(const nlohmann::ordered_json& v) {
  if (!v.is_array()) return false;
  for (const auto& e : v) {
    if (e.is_object() || e.is_array()) return false;
  }
  return true;
}

void render(const nlohmann::ordered_json& v, int indent, std::ostringstream& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (v.is_object()) {
    for (const auto& [k, e] : v.items()) {
      if (e.is_object() || (e.is_array() && !is_scalar_array(e))) {
        out << pad << k << ":\n";
        render(e, indent + 2, out);
      } else {
        out << pad << k << ": " << e.dump() << "\n";
      }
    }
  } else if (v.is_array()) {
    for (const auto& e : v) {
      if (e.is_object()) {
        std::ostringstream inner;
        render(e, indent + 2, inner);
        std::string s = inner.str();
        s.replace(static_cast<std::size_t>(indent), 2, "- ");
        out << s;
      } else {
        out << pad << "- " << e.dump() << "\n";
      }
    }
  } else {
    out << pad << v.dump() << "\n";
  }
}

}  // namespace

namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the encoder writes host order as CDR_LE");

class Writer {
 public:
  Writer() { out_ = {0x00, 0x01, 0x00, 0x00}; }  // CDR_LE encapsulation, no options
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), b, b + sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  void align(std::size_t n) {
    const std::size_t rel = out_.size() - 4;
    out_.resize(out_.size() + (n - rel % n) % n, 0);
  }
  std::vector<std::uint8_t> out_;
};

template <typename T>
T integer(const nlohmann::ordered_json& v, const std::string& field) {
  if (!v.is_number_integer()) throw EncodeError(field + ": expected an integer, got " + v.dump());
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) throw EncodeError(field + ": out of range: " + v.dump());
    return static_cast<T>(u);
  }
  const auto i = v.get<std::int64_t>();
  if (i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
      (i > 0 && static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))) {
    throw EncodeError(field + ": out of range: " + v.dump());
  }
  return static_cast<T>(i);
}

void encode_value(const Type& t, const nlohmann::ordered_json* v, Writer& w, const std::string& field) {
  static const nlohmann::ordered_json kNull;
  const nlohmann::ordered_json& x = v != nullptr ? *v : kNull;
  const bool absent = v == nullptr;
  auto number = [&]() -> double {
    if (absent) return 0.0;
    if (!x.is_number()) throw EncodeError(field + ": expected a number, got " + x.dump());
    return x.get<double>();
  };
  switch (t.kind) {
    case Kind::kBool:
      if (!absent && !x.is_boolean()) throw EncodeError(field + ": expected true or false, got " + x.dump());
      w.put<std::uint8_t>(!absent && x.get<bool>() ? 1 : 0);
      return;
    case Kind::kOctet: w.put<std::uint8_t>(absent ? 0 : integer<std::uint8_t>(x, field)); return;
    case Kind::kChar: {
      if (!absent && (!x.is_string() || x.get<std::string>().size() != 1)) throw EncodeError(field + ": expected one character");
      w.put<std::uint8_t>(absent ? 0 : static_cast<std::uint8_t>(x.get<std::string>()[0]));
      return;
    }
    case Kind::kInt16: w.put<std::int16_t>(absent ? 0 : integer<std::int16_t>(x, field)); return;
    case Kind::kUInt16: w.put<std::uint16_t>(absent ? 0 : integer<std::uint16_t>(x, field)); return;
    case Kind::kInt32: w.put<std::int32_t>(absent ? 0 : integer<std::int32_t>(x, field)); return;
    case Kind::kUInt32: w.put<std::uint32_t>(absent ? 0 : integer<std::uint32_t>(x, field)); return;
    case Kind::kInt64: w.put<std::int64_t>(absent ? 0 : integer<std::int64_t>(x, field)); return;
    case Kind::kUInt64: w.put<std::uint64_t>(absent ? 0 : integer<std::uint64_t>(x, field)); return;
    case Kind::kFloat: w.put<float>(static_cast<float>(number())); return;
    case Kind::kDouble: w.put<double>(number()); return;
    case Kind::kString: {
      if (!absent && !x.is_string()) throw EncodeError(field + ": expected a string, got " + x.dump());
      const std::string s = absent ? "" : x.get<std::string>();
      if (t.bound != 0 && s.size() > t.bound) throw EncodeError(field + ": longer than its bound " + std::to_string(t.bound));
      w.put_string(s);
      return;
    }
    case Kind::kEnum: {
      std::uint32_t index = 0;
      if (!absent) {
        if (!x.is_string()) throw EncodeError(field + ": expected an enumerator name, got " + x.dump());
        const auto it = std::find(t.enumerators.begin(), t.enumerators.end(), x.get<std::string>());
        if (it == t.enumerators.end()) {
          std::string allowed;
          for (const auto& e : t.enumerators) allowed += (allowed.empty() ? "" : ", ") + e;
          throw EncodeError(field + ": unknown enumerator " + x.dump() + " (allowed: " + allowed + ")");
        }
        index = static_cast<std::uint32_t>(it - t.enumerators.begin());
      }
      w.put<std::uint32_t>(index);
      return;
    }
    case Kind::kStruct: {
      if (!absent && !x.is_object()) throw EncodeError((field.empty() ? "sample" : field) + ": expected an object");
      if (!absent) {
        for (const auto& item : x.items()) {
          const std::string& k = item.key();
          if (std::none_of(t.members.begin(), t.members.end(), [&](const Member& m) { return m.name == k; })) {
            std::string allowed;
            for (const auto& m : t.members) allowed += (allowed.empty() ? "" : ", ") + m.name;
            throw EncodeError((field.empty() ? "" : field + ".") + k + ": unknown field of " + t.name + " (allowed: " +
                              allowed + ")");
          }
        }
      }
      for (const auto& m : t.members) {
        const nlohmann::ordered_json* child = !absent && x.contains(m.name) ? &x.at(m.name) : nullptr;
        encode_value(*m.type, child, w, field.empty() ? m.name : field + "." + m.name);
      }
      return;
    }
    case Kind::kSequence:
    case Kind::kArray: {
      if (!absent && !x.is_array()) throw EncodeError(field + ": expected a list, got " + x.dump());
      const std::size_t n = absent ? 0 : x.size();
      if (t.kind == Kind::kArray) {
        if (!absent && n != t.bound) {
          throw EncodeError(field + ": expected " + std::to_string(t.bound) + " elements, got " + std::to_string(n));
        }
        for (std::size_t i = 0; i < t.bound; ++i) {
          encode_value(*t.element, absent ? nullptr : &x.at(i), w, field + "[" + std::to_string(i) + "]");
        }
        return;
      }
      if (t.bound != 0 && n > t.bound) {
        throw EncodeError(field + ": " + std::to_string(n) + " elements exceed the bound " + std::to_string(t.bound));
      }
      w.put<std::uint32_t>(static_cast<std::uint32_t>(n));
      for (std::size_t i = 0; i < n; ++i) encode_value(*t.element, &x.at(i), w, field + "[" + std::to_string(i) + "]");
      return;
    }
  }
}

}  // namespace

std::vector<std::uint8_t> encode(const Type& type, const nlohmann::ordered_json& value) {
  Writer w;
  encode_value(type, &value, w, "");
  return w.take();
}

nlohmann::ordered_json decode(const Type& type, const std::uint8_t* data, std::size_t size) {
  Cursor in(data, size);
  in.header();
  return decode_value(type, in, "");
}

std::string to_text(const nlohmann::ordered_json& value) {
  std::ostringstream out;
  render(value, 0, out);
  return out.str();
}

}  // namespace devre::introspect
