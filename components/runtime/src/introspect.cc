#include "devre/runtime/introspect.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <cstring>
#include <set>
#include <sstream>

#include "devre/runtime/embedded.h"

namespace devre::introspect {

// ---------------------------------------------------------------------------------------------
// IDL parser

namespace {

struct Token {
  std::string text;
  int line;
  bool number;
};

std::vector<Token> tokenize(std::string_view src, std::string_view file) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  bool line_start = true;
  while (i < src.size()) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // preprocessor directive: skip the line
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < src.size() && src[i + 1] == '/') {
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < src.size() && src[i + 1] == '*') {
      i += 2;
      while (i + 1 < src.size() && !(src[i] == '*' && src[i + 1] == '/')) {
        if (src[i] == '\n') ++line;
        ++i;
      }
      i += 2;
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < src.size() && (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '_')) ++j;
      out.push_back({std::string(src.substr(i, j - i)), line, false});
      i = j;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t j = i;
      while (j < src.size() && std::isdigit(static_cast<unsigned char>(src[j]))) ++j;
      out.push_back({std::string(src.substr(i, j - i)), line, true});
      i = j;
      continue;
    }
    if (c == ':' && i + 1 < src.size() && src[i + 1] == ':') {
      out.push_back({"::", line, false});
      i += 2;
      continue;
    }
    if (std::strchr("{};,<>[]", c) != nullptr) {
      out.push_back({std::string(1, c), line, false});
      ++i;
      continue;
    }
    throw IdlError(std::string(file) + ":" + std::to_string(line) + ": unexpected character '" +
                   std::string(1, c) + "'");
  }
  return out;
}

}  // namespace

class Parser {
 public:
  Parser(TypeLibrary& lib, std::vector<Token> tokens, std::string_view file)
      : lib_(lib), tokens_(std::move(tokens)), file_(file) {}

  void definitions(bool in_module) {
    while (pos_ < tokens_.size()) {
      const std::string& t = peek();
      if (t == "}" && in_module) return;
      if (t == ";") {
        ++pos_;
      } else if (t == "module") {
        ++pos_;
        const std::string name = identifier();
        expect("{");
        scope_.push_back(name);
        definitions(true);
        scope_.pop_back();
        expect("}");
        expect(";");
      } else if (t == "struct") {
        structure();
      } else if (t == "enum") {
        enumeration();
      } else {
        fail("unsupported IDL construct '" + t + "'");
      }
    }
    if (in_module) fail("missing '}' at end of module");
  }

 private:
  const std::string& peek() const {
    static const std::string kEnd = "<end of file>";
    return pos_ < tokens_.size() ? tokens_[pos_].text : kEnd;
  }
  [[noreturn]] void fail(const std::string& what) const {
    const int line = pos_ < tokens_.size() ? tokens_[pos_].line : (tokens_.empty() ? 1 : tokens_.back().line);
    throw IdlError(std::string(file_) + ":" + std::to_string(line) + ": " + what);
  }
  void expect(const char* t) {
    if (peek() != t) fail(std::string("expected '") + t + "', got '" + peek() + "'");
    ++pos_;
  }
  std::string identifier() {
    const std::string& t = peek();
    if (pos_ >= tokens_.size() || tokens_[pos_].number || !(std::isalpha(static_cast<unsigned char>(t[0])) || t[0] == '_')) {
      fail("expected an identifier, got '" + t + "'");
    }
    return tokens_[pos_++].text;
  }
  std::size_t number() {
    if (pos_ >= tokens_.size() || !tokens_[pos_].number) fail("expected a number, got '" + peek() + "'");
    return static_cast<std::size_t>(std::stoull(tokens_[pos_++].text));
  }
  std::string scoped(const std::string& name) const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s + name;
  }
  Type& declare(Kind kind, const std::string& name) {
    const std::string full = scoped(name);
    if (lib_.named_.count(full) != 0) fail("'" + full + "' is defined twice");
    lib_.storage_.push_back(Type{kind, full, {}, {}, nullptr, 0});
    Type& t = lib_.storage_.back();
    lib_.named_.emplace(full, &t);
    return t;
  }
  const Type* resolve(const std::string& name) const {
    if (name.rfind("::", 0) == 0) {
      if (auto* t = lib_.find(name.substr(2))) return t;
    }
    for (std::size_t n = scope_.size() + 1; n-- > 0;) {
      std::string prefix;
      for (std::size_t i = 0; i < n; ++i) prefix += scope_[i] + "::";
      if (auto* t = lib_.find(prefix + name)) return t;
    }
    fail("unknown type '" + name + "'");
  }

  const Type* type_spec() {
    const std::string t = peek();
    auto prim = [&](Kind k, const char* n) {
      return lib_.primitive(k, n);
    };
    if (t == "unsigned") {
      ++pos_;
      if (peek() == "short") { ++pos_; return prim(Kind::kUInt16, "unsigned short"); }
      if (peek() == "long") {
        ++pos_;
        if (peek() == "long") { ++pos_; return prim(Kind::kUInt64, "unsigned long long"); }
        return prim(Kind::kUInt32, "unsigned long");
      }
      fail("expected 'short' or 'long' after 'unsigned'");
    }
    if (t == "long") {
      ++pos_;
      if (peek() == "long") { ++pos_; return prim(Kind::kInt64, "long long"); }
      if (peek() == "double") fail("long double is not supported");
      return prim(Kind::kInt32, "long");
    }
    if (t == "short") { ++pos_; return prim(Kind::kInt16, "short"); }
    if (t == "int16") { ++pos_; return prim(Kind::kInt16, "int16"); }
    if (t == "uint16") { ++pos_; return prim(Kind::kUInt16, "uint16"); }
    if (t == "int32") { ++pos_; return prim(Kind::kInt32, "int32"); }
    if (t == "uint32") { ++pos_; return prim(Kind::kUInt32, "uint32"); }
    if (t == "int64") { ++pos_; return prim(Kind::kInt64, "int64"); }
    if (t == "uint64") { ++pos_; return prim(Kind::kUInt64, "uint64"); }
    if (t == "boolean") { ++pos_; return prim(Kind::kBool, "boolean"); }
    if (t == "octet" || t == "uint8") { ++pos_; return prim(Kind::kOctet, "octet"); }
    if (t == "char") { ++pos_; return prim(Kind::kChar, "char"); }
    if (t == "float") { ++pos_; return prim(Kind::kFloat, "float"); }
    if (t == "double") { ++pos_; return prim(Kind::kDouble, "double"); }
    if (t == "string") {
      ++pos_;
      std::size_t bound = 0;
      if (peek() == "<") {
        ++pos_;
        bound = number();
        expect(">");
      }
      lib_.storage_.push_back(Type{Kind::kString, "string", {}, {}, nullptr, bound});
      return &lib_.storage_.back();
    }
    if (t == "sequence") {
      ++pos_;
      expect("<");
      const Type* element = type_spec();
      std::size_t bound = 0;
      if (peek() == ",") {
        ++pos_;
        bound = number();
      }
      expect(">");
      lib_.storage_.push_back(Type{Kind::kSequence, "sequence<" + element->name + ">", {}, {}, element, bound});
      return &lib_.storage_.back();
    }
    std::string name;
    if (peek() == "::") {
      ++pos_;
      name = "::";
    }
    name += identifier();
    while (peek() == "::") {
      ++pos_;
      name += "::" + identifier();
    }
    return resolve(name);
  }

  void structure() {
    ++pos_;
    const std::string name = identifier();
    if (peek() == ";") {  // forward declaration
      ++pos_;
      return;
    }
    Type& st = declare(Kind::kStruct, name);
    expect("{");
    while (peek() != "}") {
      if (pos_ >= tokens_.size()) fail("missing '}' at end of struct " + name);
      const Type* base = type_spec();
      for (;;) {
        const std::string member = identifier();
        std::vector<std::size_t> dims;
        while (peek() == "[") {
          ++pos_;
          dims.push_back(number());
          expect("]");
        }
        const Type* type = base;
        for (std::size_t d = dims.size(); d-- > 0;) {
          lib_.storage_.push_back(Type{Kind::kArray, type->name + "[" + std::to_string(dims[d]) + "]", {}, {}, type, dims[d]});
          type = &lib_.storage_.back();
        }
        for (const auto& m : st.members) {
          if (m.name == member) fail("member '" + member + "' declared twice in " + name);
        }
        st.members.push_back(Member{member, type});
        if (peek() == ",") {
          ++pos_;
          continue;
        }
        break;
      }
      expect(";");
    }
    expect("}");
    expect(";");
  }

  void enumeration() {
    ++pos_;
    Type& en = declare(Kind::kEnum, identifier());
    expect("{");
    for (;;) {
      en.enumerators.push_back(identifier());
      if (peek() == ",") {
        ++pos_;
        continue;
      }
      break;
    }
    expect("}");
    expect(";");
  }

  TypeLibrary& lib_;
  std::vector<Token> tokens_;
  std::string_view file_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
};

const Type* TypeLibrary::primitive(Kind kind, const std::string& name) {
  const std::string key = "<" + name + ">";
  auto it = named_.find(key);
  if (it != named_.end()) return it->second;
  storage_.push_back(Type{kind, name, {}, {}, nullptr, 0});
  named_.emplace(key, &storage_.back());
  return &storage_.back();
}

void TypeLibrary::parse(std::string_view text, std::string_view file_name) {
  Parser parser(*this, tokenize(text, file_name), file_name);
  parser.definitions(false);
}

const Type* TypeLibrary::find(std::string_view scoped_name) const {
  auto it = named_.find(scoped_name);
  return it == named_.end() ? nullptr : it->second;
}

std::vector<std::string> TypeLibrary::struct_names() const {
  std::vector<std::string> out;
  for (const auto& [name, type] : named_) {
    if (type->kind == Kind::kStruct) out.push_back(name);
  }
  return out;
}

namespace {

// Names of the files that `text` includes with #include "name".
std::vector<std::string> includes_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while ((pos = text.find("#include", pos)) != std::string_view::npos) {
    const std::size_t open = text.find('"', pos);
    const std::size_t eol = text.find('\n', pos);
    pos += 8;
    if (open == std::string_view::npos || open > eol) continue;
    const std::size_t close = text.find('"', open + 1);
    if (close == std::string_view::npos || close > eol) continue;
    out.emplace_back(text.substr(open + 1, close - open - 1));
  }
  return out;
}

void parse_with_includes(TypeLibrary& lib, const EmbeddedFile& f, std::vector<std::string>& done) {
  for (const auto& d : done) {
    if (d == f.name) return;
  }
  done.emplace_back(f.name);  // before recursing: an include cycle ends here
  for (const auto& inc : includes_of(f.text)) {
    for (const auto& g : devre::embedded::files()) {
      if (g.name == inc) parse_with_includes(lib, g, done);
    }
  }
  lib.parse(f.text, f.name);
}

}  // namespace

const TypeLibrary& TypeLibrary::embedded() {
  static const TypeLibrary kLibrary = [] {
    TypeLibrary lib;
    std::vector<std::string> done;
    for (const auto& f : devre::embedded::files()) {
      if (f.name.size() > 4 && f.name.substr(f.name.size() - 4) == ".idl") parse_with_includes(lib, f, done);
    }
    return lib;
  }();
  return kLibrary;
}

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
        for (const auto& [k, unused] : x.items()) {
          (void)unused;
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

namespace devre::introspect {
namespace {

std::string spell(const Type& t) {
  switch (t.kind) {
    case Kind::kBool: return "boolean";
    case Kind::kOctet: return "octet";
    case Kind::kChar: return "char";
    case Kind::kInt16: return "short";
    case Kind::kUInt16: return "unsigned short";
    case Kind::kInt32: return "long";
    case Kind::kUInt32: return "unsigned long";
    case Kind::kInt64: return "long long";
    case Kind::kUInt64: return "unsigned long long";
    case Kind::kFloat: return "float";
    case Kind::kDouble: return "double";
    case Kind::kString: return t.bound != 0 ? "string<" + std::to_string(t.bound) + ">" : "string";
    case Kind::kEnum:
    case Kind::kStruct: return t.name;
    case Kind::kSequence:
      return "sequence<" + spell(*t.element) + (t.bound != 0 ? ", " + std::to_string(t.bound) : std::string()) + ">";
    case Kind::kArray: break;  // spelled by the member declarator
  }
  throw std::logic_error("to_idl: an array has no type spelling of its own");
}

void collect(const Type& t, std::vector<const Type*>& order, std::set<const Type*>& seen) {
  if (t.element != nullptr) collect(*t.element, order, seen);
  if (t.kind != Kind::kStruct && t.kind != Kind::kEnum) return;
  if (!seen.insert(&t).second) return;
  for (const auto& m : t.members) collect(*m.type, order, seen);
  order.push_back(&t);
}

}  // namespace

std::string to_idl(const Type& type) {
  std::vector<const Type*> order;
  std::set<const Type*> seen;
  collect(type, order, seen);
  std::string out;
  for (const Type* t : order) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t p; (p = t->name.find("::", start)) != std::string::npos; start = p + 2) {
      parts.push_back(t->name.substr(start, p - start));
    }
    const std::string local = t->name.substr(start);
    std::string indent;
    for (const auto& m : parts) {
      out += indent + "module " + m + " {\n";
      indent += "  ";
    }
    if (t->kind == Kind::kEnum) {
      out += indent + "enum " + local + " {";
      for (std::size_t i = 0; i < t->enumerators.size(); ++i) {
        out += (i == 0 ? " " : ", ") + t->enumerators[i];
      }
      out += " };\n";
    } else {
      out += indent + "struct " + local + " {\n";
      for (const auto& m : t->members) {
        const Type* base = m.type;
        std::string dims;
        while (base->kind == Kind::kArray) {
          dims += "[" + std::to_string(base->bound) + "]";
          base = base->element;
        }
        out += indent + "  " + spell(*base) + " " + m.name + dims + ";\n";
      }
      out += indent + "};\n";
    }
    for (std::size_t i = parts.size(); i-- > 0;) {
      indent.resize(indent.size() - 2);
      out += indent + "};\n";
    }
  }
  return out;
}

}  // namespace devre::introspect
