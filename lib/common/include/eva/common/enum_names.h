// Names of enumerations, one table per enumeration: parsing a name and
// naming a value read the same table, so the two never drift apart, and the
// error for an unknown name lists the known ones.
//
//   constexpr EnumName<Color> kColorNames[] = {{Color::kRed, "red"}, ...};
//   ParseEnum(kColorNames, "red", "color")  -> Color::kRed
//   NameOf(kColorNames, Color::kRed)        -> "red"
#pragma once

#include <cstddef>
#include <string>

#include "eva/common/error.h"

namespace eva {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// "a, b, c": the names of a table.
template <typename E, size_t N>
std::string EnumNameList(const EnumName<E> (&table)[N]) {
  std::string list;
  for (const auto& entry : table) list += (list.empty() ? "" : ", ") + std::string(entry.name);
  return list;
}

// Throws eva::Error "unknown WHAT 'name' (a, b, c)".
template <typename E, size_t N>
E ParseEnum(const EnumName<E> (&table)[N], const std::string& name, const char* what) {
  for (const auto& entry : table) {
    if (name == entry.name) return entry.value;
  }
  throw Error(std::string("unknown ") + what + " '" + name + "' (" + EnumNameList(table) + ")");
}

template <typename E, size_t N>
std::string NameOf(const EnumName<E> (&table)[N], E value) {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

}  // namespace eva
