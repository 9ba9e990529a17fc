#pragma once
// A table entry's access to one field of NodeParams, from the chain of
// member pointers that reaches it. Private to the table.

#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "twintag/live/param_table.h"

namespace twintag::live {

template <auto... Members>
struct FieldOf {
  static auto& Ref(NodeParams& p) { return (p.*....*Members); }
  static const auto& Ref(const NodeParams& p) { return (p.*....*Members); }
  using Type = std::decay_t<decltype(Ref(std::declval<NodeParams&>()))>;
};

template <class T>
constexpr ParamType TypeFor() {
  if constexpr (std::is_same_v<T, bool>) {
    return ParamType::kBool;
  } else if constexpr (std::is_integral_v<T>) {
    return ParamType::kInt;
  } else if constexpr (std::is_same_v<T, double>) {
    return ParamType::kDouble;
  } else {
    static_assert(std::is_same_v<T, std::string>, "a parameter is a bool, an integer, a double or a string");
    return ParamType::kString;
  }
}

template <auto... Members>
ParamValue GetField(const NodeParams& p) {
  using T = typename FieldOf<Members...>::Type;
  const T& field = FieldOf<Members...>::Ref(p);
  if constexpr (TypeFor<T>() == ParamType::kInt) {
    return static_cast<int64_t>(field);
  } else {
    return field;
  }
}

template <auto... Members>
std::string SetField(const ParamValue& value, NodeParams* p) {
  using T = typename FieldOf<Members...>::Type;
  T& field = FieldOf<Members...>::Ref(*p);
  if constexpr (TypeFor<T>() == ParamType::kInt) {
    const int64_t v = std::get<int64_t>(value);
    const bool fits = std::is_unsigned_v<T>
                          ? v >= 0 && static_cast<uint64_t>(v) <= std::numeric_limits<T>::max()
                          : v >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
                                v <= static_cast<int64_t>(std::numeric_limits<T>::max());
    if (!fits) return "out of range (" + std::to_string(v) + ")";
    field = static_cast<T>(v);
  } else {
    field = std::get<T>(value);
  }
  return "";
}

template <auto... Members>
constexpr ParamAccess FieldAccess() {
  return {TypeFor<typename FieldOf<Members...>::Type>(), &GetField<Members...>, &SetField<Members...>};
}

}  // namespace twintag::live
