#pragma once
/// @file
/// An accepted interval of real values and the first invalid field of a config: the
/// freestanding half of the one validation (doc 00 "One Validate() per config struct").
/// No exceptions, no heap, no host-only headers: the controller step's config checks
/// (CheckAllocationConfig, CheckTransitionConfig) use it, and common/validate.h turns an
/// issue into a tricert::ConfigError on the host.

#include <limits>

namespace tricert {

/// An interval with open or closed ends; infinite ends mean "no bound on that side".
/// Contains() is false for NaN and for +-inf whatever the ends: a config value is finite.
struct Range {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo{-kInf};
  double hi{kInf};
  bool lo_open{true};
  bool hi_open{true};

  /// Any finite value.
  static constexpr Range Any() { return {}; }
  static constexpr Range Positive() { return {0.0, kInf, true, true}; }
  static constexpr Range NonNegative() { return {0.0, kInf, false, true}; }
  /// v > lo, v >= lo.
  static constexpr Range Above(double lo) { return {lo, kInf, true, true}; }
  static constexpr Range AtLeast(double lo) { return {lo, kInf, false, true}; }
  /// v < hi, v <= hi.
  static constexpr Range Below(double hi) { return {-kInf, hi, true, true}; }
  static constexpr Range AtMost(double hi) { return {-kInf, hi, true, false}; }
  static constexpr Range Open(double lo, double hi) { return {lo, hi, true, true}; }
  static constexpr Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi] and [lo, hi).
  static constexpr Range LeftOpen(double lo, double hi) { return {lo, hi, true, false}; }
  static constexpr Range RightOpen(double lo, double hi) { return {lo, hi, false, true}; }

  constexpr bool Contains(double v) const noexcept {
    constexpr double kMax = std::numeric_limits<double>::max();
    if (!(v >= -kMax && v <= kMax)) return false;  // NaN or infinite
    const bool lo_ok = lo_open ? v > lo : v >= lo;
    const bool hi_ok = hi_open ? v < hi : v <= hi;
    return lo_ok && hi_ok;
  }
};

/// The first invalid field of a config (field == nullptr when valid): its name relative to
/// the struct, its value, the accepted range, the unit ("" when dimensionless) and, for a
/// bound that is another field, the words that name it ("blend_airspeed_m_s").
struct ConfigIssue {
  const char* field{nullptr};
  double value{0.0};
  Range range{};
  const char* unit{""};
  const char* bound_by{nullptr};
  constexpr bool ok() const noexcept { return field == nullptr; }
};

/// Collects the first failed check (the order of the calls is the order of the report).
class IssueFinder {
 public:
  constexpr void Check(const char* field, double value, const Range& range, const char* unit = "",
                       const char* bound_by = nullptr) noexcept {
    if (issue_.ok() && !range.Contains(value)) issue_ = {field, value, range, unit, bound_by};
  }
  constexpr const ConfigIssue& issue() const noexcept { return issue_; }

 private:
  ConfigIssue issue_;
};

}  // namespace tricert
