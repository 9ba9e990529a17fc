#pragma once
// One table per enum, beside its declaration: the name a file or a log gets
// and the parser that reads it back come from the same rows, so they cannot
// drift apart.

#include <cstddef>
#include <optional>
#include <string_view>

namespace twintag {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E, std::size_t N>
constexpr const char* NameOf(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& row : table) {
    if (row.value == value) return row.name;
  }
  return "?";
}

template <typename E, std::size_t N>
constexpr std::optional<E> ParseEnum(const EnumName<E> (&table)[N], std::string_view name) {
  for (const EnumName<E>& row : table) {
    if (name == row.name) return row.value;
  }
  return std::nullopt;
}

}  // namespace twintag
