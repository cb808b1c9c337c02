#pragma once
// Introspection of the topic contract without generated code: the IDL files (embedded at build
// time) are parsed into a type library, and serialized samples (plain CDR, the 4-byte
// encapsulation header first) are decoded against it. `devre echo`, the recorder and the web
// bridge use this to handle every topic alike.
//
// The IDL subset is the one idl/ uses: modules, structs, enums, sequences (bounded or not),
// arrays, strings and the IDL primitive types. Preprocessor lines are skipped.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace devre::introspect {

class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Kind {
  kBool, kOctet, kChar, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64, kFloat, kDouble,
  kString, kEnum, kStruct, kSequence, kArray,
};

struct Type;

struct Member {
  std::string name;
  const Type* type;
};

struct Type {
  Kind kind;
  std::string name;                      // scoped name for structs and enums, else the IDL spelling
  std::vector<std::string> enumerators;  // kEnum
  std::vector<Member> members;           // kStruct
  const Type* element = nullptr;         // kSequence, kArray
  std::size_t bound = 0;                 // kArray: length; kSequence, kString: maximum (0 = none)
};

class TypeLibrary {
 public:
  TypeLibrary() = default;
  TypeLibrary(const TypeLibrary&) = delete;  // types point into storage_: never copied
  TypeLibrary& operator=(const TypeLibrary&) = delete;
  TypeLibrary(TypeLibrary&&) = default;
  TypeLibrary& operator=(TypeLibrary&&) = default;
  // Parses one IDL file's text. Throws IdlError "FILE:LINE: problem".
  void parse(std::string_view text, std::string_view file_name);
  // A struct or enum by scoped name ("devre::sensors::Heading"), or nullptr.
  const Type* find(std::string_view scoped_name) const;
  std::vector<std::string> struct_names() const;
  // The library of the embedded idl/*.idl files.
  static const TypeLibrary& embedded();

 private:
  friend class Parser;
  const Type* primitive(Kind kind, const std::string& name);
  std::deque<Type> storage_;
  std::map<std::string, const Type*, std::less<>> named_;
};

// Decodes one serialized sample (with its encapsulation header). Enums decode to their
// enumerator names. Throws DecodeError naming the field where the data ran out or was invalid.
nlohmann::ordered_json decode(const Type& type, const std::uint8_t* data, std::size_t size);

// Encodes a JSON object as a serialized sample (plain CDR, little endian, with its encapsulation
// header). Absent fields take their zero value (0, "", the first enumerator, empty sequence);
// unknown fields, wrong types, out-of-range integers, unknown enumerators, wrong array lengths
// and sequences beyond their bound throw EncodeError naming the field.
class EncodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
std::vector<std::uint8_t> encode(const Type& type, const nlohmann::ordered_json& value);

// A self-contained IDL text for `type`: every struct and enum it uses, dependencies first, each
// in its modules, every reference fully scoped, no preprocessor lines (MCAP's `omgidl` schema
// encoding, the Foxglove WebSocket protocol's schemas). parse() reads it back to the same types.
std::string to_idl(const Type& type);

// A readable, YAML-like multi-line rendering of a decoded sample.
std::string to_text(const nlohmann::ordered_json& value);

}  // namespace devre::introspect
