// One table per enum for the names its values have in files and messages, used both ways:
// ToString (value -> name) and Parse (name -> value) read the same table, and an unknown name's
// message lists the table's names. Shared by all layers, like error.hpp.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace pbtune {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `table`, "?" when it is not there.
template <typename E, std::size_t N>
constexpr const char* NameIn(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  return "?";
}

// The value named `name` in `table` into `value`; false (value untouched) for an unknown name.
template <typename E, std::size_t N>
bool ValueIn(const EnumName<E> (&table)[N], std::string_view name, E& value) {
  for (const EnumName<E>& e : table) {
    if (name == e.name) {
      value = e.value;
      return true;
    }
  }
  return false;
}

// The table's names for a message: "a, b or c".
template <typename E, std::size_t N>
std::string NamesIn(const EnumName<E> (&table)[N]) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) list += i + 1 == N ? " or " : ", ";
    list += table[i].name;
  }
  return list;
}

}  // namespace pbtune
