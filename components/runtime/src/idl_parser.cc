// The IDL parser of the introspection (devre/runtime/introspect.h): tokens, the parser of the
// IDL subset idl/ uses, and the type library, with the embedded contract's files.
#include "devre/runtime/introspect.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "devre/runtime/embedded.h"

namespace devre::introspect {

// ---------------------------------------------------------------------------------------------
// IDL parser

// A token of the IDL text. Not in the anonymous namespace: the Parser (TypeLibrary's friend,
// so of this namespace) holds them.
struct IdlToken {
  std::string text;
  int line;
  bool number;
};

namespace {

std::vector<IdlToken> tokenize(std::string_view src, std::string_view file) {
  std::vector<IdlToken> out;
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
  Parser(TypeLibrary& lib, std::vector<IdlToken> tokens, std::string_view file)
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
  // Takes the next token if it is `t`.
  bool accept(const char* t) {
    if (peek() != t) return false;
    ++pos_;
    return true;
  }
  void expect(const char* t) {
    if (!accept(t)) fail(std::string("expected '") + t + "', got '" + peek() + "'");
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
      if (accept("<")) {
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
      if (accept(",")) bound = number();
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
    if (accept(";")) return;  // a forward declaration
    Type& st = declare(Kind::kStruct, name);
    expect("{");
    while (peek() != "}") {
      if (pos_ >= tokens_.size()) fail("missing '}' at end of struct " + name);
      const Type* base = type_spec();
      do {
        const std::string member = identifier();
        std::vector<std::size_t> dims;
        while (accept("[")) {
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
      } while (accept(","));
      expect(";");
    }
    expect("}");
    expect(";");
  }

  void enumeration() {
    ++pos_;
    Type& en = declare(Kind::kEnum, identifier());
    expect("{");
    do {
      en.enumerators.push_back(identifier());
    } while (accept(","));
    expect("}");
    expect(";");
  }

  TypeLibrary& lib_;
  std::vector<IdlToken> tokens_;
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

}  // namespace devre::introspect
