#pragma once
/// @file
/// Second-order command filter for the attitude references (doc 01 s4: the attitude
/// channels need phi_d', Assumption 1):  q'' = wn^2 (r - q) - 2 zeta wn q'.
/// Returns the filtered value q and its derivative q'. Header-only, any scalar T.

namespace tricert::controller {

template <typename T>
struct CommandFilterState {
  T q{0};      ///< filtered reference
  T q_dot{0};  ///< its derivative
};

template <typename T>
class CommandFilter {
 public:
  CommandFilter() = default;
  CommandFilter(double wn_rad_s, double zeta)
      : wn2_(static_cast<T>(wn_rad_s * wn_rad_s)), two_zeta_wn_(static_cast<T>(2 * zeta * wn_rad_s)) {}

  /// d/dt of the filter state for the raw reference r.
  CommandFilterState<T> CalcDerivative(const CommandFilterState<T>& s, const T& r) const noexcept {
    return {s.q_dot, wn2_ * (r - s.q) - two_zeta_wn_ * s.q_dot};
  }

 private:
  T wn2_{0};
  T two_zeta_wn_{0};
};

}  // namespace tricert::controller
