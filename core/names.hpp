// An enum's names as a table of (value, name) pairs: one list gives both directions, where a switch per
// direction wrote every name twice.
#pragma once

#include <cstddef>
#include <string_view>

namespace pav::core {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name table lists for value; `fallback` (the first entry's name when null) for a value it does not
/// list, as an enum cast from a bad number.
template <class E, std::size_t N>
constexpr const char* nameOf(const EnumName<E> (&table)[N], E value, const char* fallback = nullptr) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  return fallback ? fallback : table[0].name;
}

/// The value table names `name`; false (out untouched) when it names none.
template <class E, std::size_t N>
constexpr bool valueOf(const EnumName<E> (&table)[N], std::string_view name, E& out) {
  for (const EnumName<E>& e : table) {
    if (name == e.name) {
      out = e.value;
      return true;
    }
  }
  return false;
}

}  // namespace pav::core
