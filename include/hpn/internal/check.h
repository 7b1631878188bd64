// hpn/internal/check.h: argument checks for public entry points (STYLE: errors).
//
// Messages follow one shape, "<function>: <name> is <value>, but must be <rule>.", so a
// caller reads which function refused which argument and why. Sizes and options throw
// std::invalid_argument, out-of-domain values std::domain_error. HPN_DCHECK is for
// programmer errors only: it aborts in debug builds and is compiled out in release.
#ifndef HPN_INTERNAL_CHECK_H_
#define HPN_INTERNAL_CHECK_H_

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "hpn/argument_error.h"

namespace hpn::internal {

// Numbers as a person typed them: floating point in the shortest form that reads back
// to the same value (0.1, not 0.10000000000000001).
template <typename T>
std::string FormatValue(const T& value) {
  if constexpr (std::is_floating_point_v<T>) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
  } else {
    std::ostringstream out;
    out << value;
    return out.str();
  }
}

// `message` names what is wrong; with an `argument`, it is the rest of the sentence
// after the argument's name ("is -1, but must be positive."). Sizes and options throw
// InvalidArgument, values DomainError (hpn/argument_error.h).
[[noreturn]] inline void ThrowInvalidArgument(std::string_view function, std::string_view argument,
                                              std::string_view detail) {
  throw InvalidArgument(std::string(function), std::string(argument), std::string(detail));
}
[[noreturn]] inline void ThrowInvalidArgument(std::string_view function, std::string_view message) {
  ThrowInvalidArgument(function, "", message);
}
[[noreturn]] inline void ThrowDomainError(std::string_view function, std::string_view argument,
                                          std::string_view detail) {
  throw DomainError(std::string(function), std::string(argument), std::string(detail));
}
[[noreturn]] inline void ThrowDomainError(std::string_view function, std::string_view message) {
  ThrowDomainError(function, "", message);
}

template <typename T>
void CheckPositive(std::string_view function, std::string_view name, T value) {
  if (!(value > T(0))) {
    ThrowDomainError(function, name, "is " + FormatValue(value) + ", but must be positive.");
  }
}

template <typename T>
void CheckNonNegative(std::string_view function, std::string_view name, T value) {
  if (!(value >= T(0))) {
    ThrowDomainError(function, name, "is " + FormatValue(value) + ", but must be non-negative.");
  }
}

template <typename T>
void CheckInRange(std::string_view function, std::string_view name, T value, T low,
                  T high) {
  if (!(value >= low && value <= high)) {
    ThrowDomainError(function, name,
                     "is " + FormatValue(value) + ", but must be in [" + FormatValue(low) + ", " +
                         FormatValue(high) + "].");
  }
}

inline void CheckFinite(std::string_view function, std::string_view name, double value) {
  if (!std::isfinite(value)) {
    ThrowDomainError(function, name, "is " + FormatValue(value) + ", but must be finite.");
  }
}

template <typename A, typename B>
void CheckSizeMatch(std::string_view function, std::string_view name_a, A size_a,
                    std::string_view name_b, B size_b) {
  if (static_cast<long long>(size_a) != static_cast<long long>(size_b)) {
    ThrowInvalidArgument(function, name_a,
                         "has size " + FormatValue(size_a) + ", but must match " +
                             std::string(name_b) + " (" + FormatValue(size_b) + ").");
  }
}

// Checks every coefficient of an Eigen matrix or vector; names the first bad one as
// name(row, col).
template <typename Derived>
void CheckAllFinite(std::string_view function, std::string_view name,
                    const Derived& values) {
  for (long c = 0; c < values.cols(); ++c) {
    for (long r = 0; r < values.rows(); ++r) {
      const double v = static_cast<double>(values(r, c));
      if (!std::isfinite(v)) {
        ThrowDomainError(function, std::string(name) + "(" + std::to_string(r) + ", " + std::to_string(c) + ")",
                         "is " + FormatValue(v) + ", but must be finite.");
      }
    }
  }
}

}  // namespace hpn::internal

#ifdef NDEBUG
#define HPN_DCHECK(cond, msg) ((void)0)
#else
#define HPN_DCHECK(cond, msg)                                                    \
  do {                                                                           \
    if (!(cond)) {                                                               \
      std::fprintf(stderr, "%s:%d: HPN_DCHECK(%s) failed: %s\n", __FILE__,       \
                   __LINE__, #cond, msg);                                        \
      std::abort();                                                              \
    }                                                                            \
  } while (0)
#endif

#endif  // HPN_INTERNAL_CHECK_H_
