// hpn/internal/enum_names.h: one table of names per enum, so that an enum's ToString and
// its Parse cannot drift apart and every "must be a, b or c" message lists the same names.
// HPN_ENUM_NAMES declares the table and both functions beside the enum, in its namespace:
//
//   enum class Activation { kTanh, kRelu };
//   HPN_ENUM_NAMES(Activation, ParseActivation, "activation",
//                  {Activation::kTanh, "tanh"}, {Activation::kRelu, "relu"})
//   // const char* ToString(Activation);  Activation ParseActivation(std::string_view);
//
// A second name for one value is an alias: Parse accepts it, ToString gives the first.
#ifndef HPN_INTERNAL_ENUM_NAMES_H_
#define HPN_INTERNAL_ENUM_NAMES_H_

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "hpn/internal/check.h"

namespace hpn::internal {

template <typename Enum, size_t N>
struct EnumNames {
  std::array<std::pair<Enum, const char*>, N> entries;

  const char* Name(Enum value) const {
    for (const auto& [e, name] : entries) {
      if (e == value) return name;
    }
    return "unknown";
  }

  // "a, b or c": the names in table order.
  std::string Alternatives() const {
    std::string out;
    for (size_t i = 0; i < N; ++i) {
      out += entries[i].second;
      if (i + 2 < N) out += ", ";
      if (i + 2 == N) out += " or ";
    }
    return out;
  }

  // Throws InvalidArgument "<what> is '<text>', but must be a, b or c." otherwise.
  Enum Parse(std::string_view text, std::string_view what) const {
    for (const auto& [e, name] : entries) {
      if (text == name) return e;
    }
    ThrowInvalidArgument("Parse", what, "is '" + std::string(text) + "', but must be " + Alternatives() + ".");
  }
};

// The table's type without spelling N: MakeEnumNames<Enum>({...}).
template <typename Enum, size_t N>
constexpr EnumNames<Enum, N> MakeEnumNames(const std::pair<Enum, const char*> (&entries)[N]) {
  EnumNames<Enum, N> table{};
  for (size_t i = 0; i < N; ++i) table.entries[i] = entries[i];
  return table;
}

}  // namespace hpn::internal

// k<Enum>Names, ToString(Enum) and ParseFunction(text), which throws InvalidArgument
// "<what> is '<text>', but must be a, b or c." for a name not in the table.
#define HPN_ENUM_NAMES(Enum, ParseFunction, what, ...)                                          \
  inline constexpr auto k##Enum##Names = ::hpn::internal::MakeEnumNames<Enum>({__VA_ARGS__}); \
  inline const char* ToString(Enum value) { return k##Enum##Names.Name(value); }                \
  inline Enum ParseFunction(std::string_view text) { return k##Enum##Names.Parse(text, what); }

#endif  // HPN_INTERNAL_ENUM_NAMES_H_
