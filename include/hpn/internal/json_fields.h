// hpn/internal/json_fields.h: a typed record's JSON from one table of its fields, so each
// key is spelled once, for writing and for reading back (a saved report, or a record that
// came from another MPI rank).
//
//   struct Cell {
//     double success_rate = 0.0;
//     double tracking_error = 0.0;
//     static constexpr auto Fields() {
//       return std::tuple{JsonField{"success_rate", &Cell::success_rate},
//                         JsonField{"tracking_error", &Cell::tracking_error}};
//     }
//   };
//   nlohmann::json j = FieldsToJson(cell);        // {"success_rate": ..., "tracking_error": ...}
//   Cell back = FieldsFromJson<Cell>(j);
//
// A key may name a path ("controllers/clone"); a member whose type has Fields() is written
// as a nested object, a std::map<std::string, V> as an object and a std::vector<V> as an
// array of V's, a member with its own ToJson() by it (written only); an empty
// std::optional as null, or not at all (WhenEmpty::kOmitted). A
// double is written as it is: a NaN reaches the report writer, which refuses it, so a
// figure that may be undefined is a std::optional<double>. Keys the table does not name
// are ignored on reading. A derived record may extend its base's table:
// std::tuple_cat(Base::Fields(), std::tuple{...}).
#ifndef HPN_INTERNAL_JSON_FIELDS_H_
#define HPN_INTERNAL_JSON_FIELDS_H_

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace hpn::internal {

// What an empty std::optional member writes: null (an undefined figure: a metric with no
// wrong operator, a collapsed encoder) or nothing (a part the run did not do).
enum class WhenEmpty { kNull, kOmitted };

template <typename T, typename M>
struct JsonField {
  const char* key;  // '/' between levels
  M T::*member;
  WhenEmpty empty = WhenEmpty::kNull;
};
// Spelled out for compilers without C++20's deduction for aggregates.
template <typename T, typename M>
JsonField(const char*, M T::*, WhenEmpty = WhenEmpty::kNull) -> JsonField<T, M>;

// Fields() for a record whose keys are its members' names, each named once:
//
//   struct Cell {
//     double success_rate = 0.0, tracking_error = 0.0;
//     HPN_JSON_FIELDS(Cell, success_rate, tracking_error)
//   };
//
// (a table with paths, other keys, WhenEmpty or a base's fields is written out as above).
// nlohmann's NLOHMANN_JSON_PASTE, which its own NLOHMANN_DEFINE_TYPE_* macros use, applies
// the entry to each member.
#ifndef NLOHMANN_JSON_PASTE
#error "HPN_JSON_FIELDS needs NLOHMANN_JSON_PASTE from nlohmann/json.hpp (3.9 or later)"
#endif
#define HPN_JSON_FIELD_ENTRY_(member) ::hpn::internal::JsonField{#member, &HpnJsonRecord_::member},
#define HPN_JSON_FIELDS(Type, ...)                                               \
  static constexpr auto Fields() {                                              \
    using HpnJsonRecord_ = Type;                                                 \
    return std::tuple{NLOHMANN_JSON_PASTE(HPN_JSON_FIELD_ENTRY_, __VA_ARGS__)}; \
  }

// A derived record inherits its base's Fields(): it must declare its own to extend it, or
// its own members are not in its JSON.
template <typename T>
concept HasJsonFields = requires { T::Fields(); };

template <HasJsonFields T>
nlohmann::json FieldsToJson(const T& record);
template <HasJsonFields T>
T FieldsFromJson(const nlohmann::json& j);

namespace json_fields_detail {

inline nlohmann::json::json_pointer Pointer(const char* key) { return nlohmann::json::json_pointer("/" + std::string(key)); }

template <typename M>
struct IsMap : std::false_type {};
template <typename V>
struct IsMap<std::map<std::string, V>> : std::true_type {};
template <typename M>
struct IsVector : std::false_type {};
template <typename V>
struct IsVector<std::vector<V>> : std::true_type {};
template <typename M>
struct IsOptional : std::false_type {};
template <typename V>
struct IsOptional<std::optional<V>> : std::true_type {};

// A member's value: a record by its table, a map (keys a run chooses: regimes, budgets)
// or a vector by its elements, anything else as nlohmann converts it.
template <typename M>
nlohmann::json Write(const M& value) {
  if constexpr (IsOptional<M>::value) {
    return value ? Write(*value) : nlohmann::json(nullptr);
  } else if constexpr (HasJsonFields<M>) {
    return FieldsToJson(value);
  } else if constexpr (requires { value.ToJson(); }) {  // a record with its own writer (a solver's summary)
    return value.ToJson();
  } else if constexpr (IsMap<M>::value) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [key, v] : value) j[key] = Write(v);
    return j;
  } else if constexpr (IsVector<M>::value) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : value) j.push_back(Write(v));
    return j;
  } else {
    return value;
  }
}

template <typename M>
M Read(const nlohmann::json& j) {
  if constexpr (IsOptional<M>::value) {
    return j.is_null() ? M() : M(Read<typename M::value_type>(j));
  } else if constexpr (HasJsonFields<M>) {
    return FieldsFromJson<M>(j);
  } else if constexpr (IsMap<M>::value) {
    M out;
    for (const auto& [key, v] : j.items()) out.emplace(key, Read<typename M::mapped_type>(v));
    return out;
  } else if constexpr (IsVector<M>::value) {
    M out;
    for (const auto& v : j) out.push_back(Read<typename M::value_type>(v));
    return out;
  } else if constexpr (std::is_floating_point_v<M>) {
    return j.is_null() ? std::numeric_limits<M>::quiet_NaN() : j.get<M>();
  } else {
    return j.get<M>();
  }
}

}  // namespace json_fields_detail

template <HasJsonFields T>
nlohmann::json FieldsToJson(const T& record) {
  nlohmann::json j = nlohmann::json::object();
  const auto write = [&](const auto& field) {
    const auto& value = record.*field.member;
    if constexpr (json_fields_detail::IsOptional<std::remove_cvref_t<decltype(value)>>::value) {
      if (!value && field.empty == WhenEmpty::kOmitted) return;
    }
    j[json_fields_detail::Pointer(field.key)] = json_fields_detail::Write(value);
  };
  std::apply([&](const auto&... field) { (write(field), ...); }, T::Fields());
  return j;
}

// Throws nlohmann's out_of_range for a missing key and type_error for a value of another
// type.
template <HasJsonFields T>
T FieldsFromJson(const nlohmann::json& j) {
  T record{};
  const auto read = [&](const auto& field) {
    using M = std::remove_cvref_t<decltype(record.*field.member)>;
    const nlohmann::json::json_pointer key = json_fields_detail::Pointer(field.key);
    if constexpr (json_fields_detail::IsOptional<M>::value) {
      if (field.empty == WhenEmpty::kOmitted && !j.contains(key)) return;
    }
    record.*field.member = json_fields_detail::Read<M>(j.at(key));
  };
  std::apply([&](const auto&... field) { (read(field), ...); }, T::Fields());
  return record;
}

}  // namespace hpn::internal

#endif  // HPN_INTERNAL_JSON_FIELDS_H_
