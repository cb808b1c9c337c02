#pragma once
// An enumeration's names written once: one table of (value, name) pairs serves to_string and
// parsing alike, so the two directions cannot disagree.

#include <cstddef>
#include <optional>
#include <string_view>

namespace devre {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `table` ("?" for a value the table lacks).
template <typename E, std::size_t N>
constexpr const char* name_of(const EnumName<E> (&table)[N], E value) {
  for (const auto& e : table) {
    if (e.value == value) return e.name;
  }
  return "?";
}

// The value named `name` in `table`, if any.
template <typename E, std::size_t N>
constexpr std::optional<E> value_named(const EnumName<E> (&table)[N], std::string_view name) {
  for (const auto& e : table) {
    if (name == e.name) return e.value;
  }
  return std::nullopt;
}

}  // namespace devre
