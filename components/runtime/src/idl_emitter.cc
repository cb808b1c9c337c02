// The IDL emitter of the introspection (devre/runtime/introspect.h): a type and everything it
// uses as one self-contained IDL text (the recorder's omgidl schemas).
#include "devre/runtime/introspect.h"

#include <set>
#include <sstream>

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
