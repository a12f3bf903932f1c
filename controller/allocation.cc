#include "controller/allocation.h"

#include <cmath>
#include <cstddef>
#include <numbers>

#include "common/scalars.h"
#include "model/vehicle_params.h"

namespace tricert::controller {

namespace {

/// One constraint of the two-variable LP: lo <= p + q s + a Z <= hi, s the scale being
/// maximised in [0, 1], Z the thrust.
template <typename T>
struct LpRow {
  T p, q, a, lo, hi;
};

/// The largest s in [0, 1] for which some Z satisfies every row (Fourier-Motzkin: each
/// row with a != 0 bounds Z by a line in s; every lower bound must stay below every upper
/// bound). False when no s in [0, 1] is feasible.
template <typename T, std::size_t N>
bool MaxFeasibleScale(const std::array<LpRow<T>, N>& rows, const T& tiny, T* s_max) noexcept {
  std::array<T, N> l0{}, l1{}, u0{}, u1{};
  std::size_t nl = 0, nu = 0;
  T s_lo(0), s_hi(1);
  for (const LpRow<T>& r : rows) {
    if (IsLess(tiny, Abs(r.a))) {
      const T inv = T(1) / r.a;
      const T b_lo = (r.lo - r.p) * inv, b_hi = (r.hi - r.p) * inv, slope = -r.q * inv;
      const bool pos = IsLess(T(0), r.a);
      l0[nl] = pos ? b_lo : b_hi;
      l1[nl++] = slope;
      u0[nu] = pos ? b_hi : b_lo;
      u1[nu++] = slope;
    } else if (IsLess(tiny, Abs(r.q))) {
      const T e_lo = (r.lo - r.p) / r.q, e_hi = (r.hi - r.p) / r.q;
      const bool pos = IsLess(T(0), r.q);
      s_lo = Max(s_lo, pos ? e_lo : e_hi);
      s_hi = Min(s_hi, pos ? e_hi : e_lo);
    } else if (IsLess(r.p, r.lo) || IsLess(r.hi, r.p)) {
      return false;
    }
  }
  for (std::size_t j = 0; j < nl; ++j) {
    for (std::size_t k = 0; k < nu; ++k) {
      // l0 + l1 s <= u0 + u1 s  <=>  alpha + beta s <= 0.
      const T alpha = l0[j] - u0[k], beta = l1[j] - u1[k];
      if (IsLess(tiny, Abs(beta))) {
        const T root = -alpha / beta;
        if (IsLess(T(0), beta)) {
          s_hi = Min(s_hi, root);
        } else {
          s_lo = Max(s_lo, root);
        }
      } else if (IsLess(T(0), alpha)) {
        return false;
      }
    }
  }
  if (IsLess(s_hi, s_lo)) return false;
  *s_max = s_hi;
  return true;
}

/// The Z closest to `target` that satisfies every row at scale s (the midpoint of the
/// bounds when round-off left them crossed).
template <typename T, std::size_t N>
T ClosestFeasibleThrust(const std::array<LpRow<T>, N>& rows, const T& s, const T& tiny,
                        const T& target) noexcept {
  bool have_lo = false, have_hi = false;
  T z_lo(0), z_hi(0);
  for (const LpRow<T>& r : rows) {
    if (!IsLess(tiny, Abs(r.a))) continue;
    const T p = r.p + r.q * s;
    const T b1 = (r.lo - p) / r.a, b2 = (r.hi - p) / r.a;
    const bool pos = IsLess(T(0), r.a);
    const T lower = pos ? b1 : b2, upper = pos ? b2 : b1;
    z_lo = have_lo ? Max(z_lo, lower) : lower;
    z_hi = have_hi ? Min(z_hi, upper) : upper;
    have_lo = have_hi = true;
  }
  if (!have_lo) return target;
  if (IsLess(z_hi, z_lo)) return T(0.5) * (z_lo + z_hi);
  return Clamp(target, z_lo, z_hi);
}

}  // namespace

AllocationConfigIssue CheckAllocationConfig(const AllocationConfig& c) noexcept {
  constexpr double kHalfPi = 0.5 * std::numbers::pi;
  const Range pos = Range::Positive(), nonneg = Range::NonNegative();
  IssueFinder k;
  k.Check("front_rotor_spacing_m", c.front_rotor_spacing_m, pos, "m");
  k.Check("front_rotor_offset_m", c.front_rotor_offset_m, pos, "m");
  k.Check("rear_rotor_offset_m", c.rear_rotor_offset_m, pos, "m");
  k.Check("rear_cant_rad", c.rear_cant_rad, Range::Open(-kHalfPi, kHalfPi), "rad");
  k.Check("rear_cant_plane", static_cast<double>(c.rear_cant_plane), Range::Closed(0, 1), "",
          "kYZ = 0 or kXZ = 1");
  k.Check("thrust_coeff_N_s2", c.thrust_coeff_N_s2, pos, "N s^2");
  k.Check("torque_coeff_Nm_s2", c.torque_coeff_Nm_s2, nonneg, "N m s^2");
  k.Check("rotor_max_thrust_N", c.rotor_max_thrust_N, pos, "N");
  // The tilt range contains hover (0) and fixed-wing flight (pi/2).
  k.Check("tilt_min_rad", c.tilt_min_rad, Range::Closed(-kHalfPi, 0), "rad");
  k.Check("tilt_max_rad", c.tilt_max_rad, Range::Closed(kHalfPi, std::numbers::pi), "rad");
  k.Check("tilt_diff_max_rad", c.tilt_diff_max_rad, Range::Closed(0, 0.5 * kHalfPi), "rad");
  k.Check("elevon_max_rad", c.elevon_max_rad, Range::Open(0, kHalfPi), "rad");
  k.Check("air_density_kg_m3", c.air_density_kg_m3, pos, "kg/m^3");
  k.Check("wing_area_m2", c.wing_area_m2, pos, "m^2");
  k.Check("wing_span_m", c.wing_span_m, pos, "m");
  k.Check("mean_chord_m", c.mean_chord_m, pos, "m");
  k.Check("c_ell_delta_a", c.c_ell_delta_a, Range::Any(), "1/rad");
  k.Check("c_m_delta_e", c.c_m_delta_e, Range::Any(), "1/rad");
  k.Check("c_n_delta_a", c.c_n_delta_a, Range::Any(), "1/rad");
  k.Check("blend_airspeed_m_s", c.blend_airspeed_m_s, nonneg, "m/s");
  k.Check("transition_airspeed_m_s", c.transition_airspeed_m_s, Range::Above(c.blend_airspeed_m_s),
          "m/s", "blend_airspeed_m_s");
  k.Check("yaw_thrust_band", c.yaw_thrust_band, nonneg);
  k.Check("front_cos_guard", c.front_cos_guard, Range::Open(0, 1));
  k.Check("newton_iterations", static_cast<double>(c.newton_iterations), Range::Closed(1, 50));
  k.Check("desaturation_passes", static_cast<double>(c.desaturation_passes), Range::Closed(1, 20));
  k.Check("limit_tolerance", c.limit_tolerance, Range::Closed(0, 0.1));
  k.Check("shortfall_tolerance", c.shortfall_tolerance, nonneg, "N or N m");
  return k.issue();
}

AllocationConfig FromVehicle(const model::VehicleParams& p) {
  AllocationConfig c;
  c.front_rotor_spacing_m = p.front_rotor_spacing_m;
  c.front_rotor_offset_m = p.front_rotor_offset_m;
  c.rear_rotor_offset_m = p.rear_rotor_offset_m;
  c.rear_cant_rad = p.rear_cant_rad;
  c.thrust_coeff_N_s2 = p.thrust_coeff_N_s2;
  c.torque_coeff_Nm_s2 = p.torque_coeff_Nm_s2;
  c.rotor_max_thrust_N = p.rotor_max_thrust_N;
  c.wing_span_m = p.wing_span_m;
  c.mean_chord_m = p.mean_chord_m;
  c.wing_area_m2 = p.WingArea();
  c.rear_cant_plane = p.rear_cant_plane;
  c.tilt_min_rad = p.tilt_min_rad;
  c.tilt_max_rad = p.tilt_max_rad;
  c.tilt_diff_max_rad = p.tilt_diff_max_rad;
  c.elevon_max_rad = p.elevon_max_rad;
  c.air_density_kg_m3 = p.air_density_kg_m3;
  c.c_ell_delta_a = p.aero.c_ell_delta_a;
  c.c_m_delta_e = p.aero.cm_delta_e;
  c.c_n_delta_a = p.aero.cn_delta_a;
  return c;
}

template <typename T>
ControlAllocator<T>::ControlAllocator(const AllocationConfig& c) {
  // The constant part of the map, in double, cast once (doc 00).
  const double h = 0.5 * c.front_rotor_spacing_m;
  const double l2 = c.front_rotor_offset_m, l3 = c.rear_rotor_offset_m;
  const double k = c.torque_coeff_Nm_s2 / c.thrust_coeff_N_s2;
  const double cg = std::cos(c.rear_cant_rad), sg = std::sin(c.rear_cant_rad);
  const bool yz = c.rear_cant_plane == RearCantPlane::kYZ;
  const double ax = yz ? 0.0 : -k * sg;
  const double ly = yz ? l3 * cg + k * sg : l3 * cg;
  const double lz = yz ? k * cg - l3 * sg : k * cg;
  // A^-1 in closed form: thrust and My give T_2 and S = V_0 + V_1 (2x2, det -(L2 cg + ly));
  // Mx, Mz less the rear's share give V_0 - V_1 and D (2x2, det h^2 + k^2 > 0).
  const double p = l2 * cg + ly, kk = h * h + k * k;
  const double t2[4] = {l2 / p, 0.0, -1.0 / p, 0.0};
  const double s[4] = {1.0 - cg * l2 / p, 0.0, cg / p, 0.0};
  const double mx[4] = {-ax * t2[0], 1.0, -ax * t2[2], 0.0};
  const double mz[4] = {-lz * t2[0], 0.0, -lz * t2[2], 1.0};
  for (int j = 0; j < 4; ++j) {
    const double diff = (h * mx[j] + k * mz[j]) / kk;
    const double d = (h * mz[j] - k * mx[j]) / kk;
    ainv_[0][j] = Cast<T>(0.5 * (s[j] + diff));
    ainv_[1][j] = Cast<T>(0.5 * (s[j] - diff));
    ainv_[2][j] = Cast<T>(t2[j]);
    ainv_[3][j] = Cast<T>(d);
  }
  h_ = Cast<T>(h);
  l2_ = Cast<T>(l2);
  k_ = Cast<T>(k);
  cg_ = Cast<T>(cg);
  ax_ = Cast<T>(ax);
  ly_ = Cast<T>(ly);
  lz_ = Cast<T>(lz);

  t_max_ = Cast<T>(c.rotor_max_thrust_N);
  kf_ = Cast<T>(c.thrust_coeff_N_s2);
  inv_kf_ = Cast<T>(1.0 / c.thrust_coeff_N_s2);
  w_max_ = Cast<T>(std::sqrt(c.rotor_max_thrust_N / c.thrust_coeff_N_s2));
  tilt_min_ = Cast<T>(c.tilt_min_rad);
  tilt_max_ = Cast<T>(c.tilt_max_rad);
  diff_max_ = Cast<T>(c.tilt_diff_max_rad);
  e_max_ = Cast<T>(c.elevon_max_rad);
  half_rho_ = Cast<T>(0.5 * c.air_density_kg_m3);
  roll_auth_ = Cast<T>(c.wing_area_m2 * c.wing_span_m * c.c_ell_delta_a);
  pitch_auth_ = Cast<T>(c.wing_area_m2 * c.mean_chord_m * c.c_m_delta_e);
  yaw_auth_ = Cast<T>(c.wing_area_m2 * c.wing_span_m * c.c_n_delta_a);
  v_blend_ = Cast<T>(c.blend_airspeed_m_s);
  inv_blend_span_ = Cast<T>(1.0 / (c.transition_airspeed_m_s - c.blend_airspeed_m_s));
  cos_guard_ = Cast<T>(c.front_cos_guard);
  yaw_thrust_band_ = Cast<T>(c.yaw_thrust_band);

  // Tolerances from T's epsilon (doc 00: no FLT_EPSILON) and the config.
  const double eps = Epsilon<T>();
  const double t_max = c.rotor_max_thrust_N;
  slack_t_ = Cast<T>(64.0 * eps * t_max);
  slack_angle_ = Cast<T>(64.0 * eps * std::numbers::pi);
  lp_slack_t_ = Cast<T>(16.0 * eps * t_max);
  rp_backoff_ = Cast<T>(64.0 * eps);
  lp_slack_angle_ = Cast<T>(16.0 * eps * std::numbers::pi);
  tol_t_ = Cast<T>(c.limit_tolerance * t_max + 64.0 * eps * t_max);
  tol_angle_ = Cast<T>(c.limit_tolerance * (c.tilt_max_rad - c.tilt_min_rad) +
                       64.0 * eps * std::numbers::pi);
  tol_shortfall_ = Cast<T>(std::fmax(c.shortfall_tolerance, 64.0 * eps * 3.0 * t_max));
  // Guards that do not fit every type (a Q format) come from its traits (common/scalars.h).
  using Traits = ScalarTraits<T>;
  det_min_ = Cast<T>(std::fmax(Traits::kGuardFloor, 16.0 * eps) * t_max);
  converged_residual_ = Cast<T>(std::fmax(Traits::kGuardFloor, 1024.0 * eps) * 3.0 * t_max);
  angle_weight_ = Cast<T>(t_max / std::fmax(c.tilt_diff_max_rad, 1e-3));
  tiny_ = Cast<T>(Traits::kTiny);
  cap_thrust_ = Cast<T>(100.0 * 3.0 * t_max);
  cap_moment_ = Cast<T>(100.0 * 3.0 * t_max * (c.front_rotor_spacing_m + l2 + l3));
  cap_airspeed_ = Cast<T>(340.0);
  finite_limit_ = Cast<T>(Traits::kInputLimit);
  newton_delta_cap_ = Cast<T>(std::numbers::pi / 3.0);
  auth_min_ = Cast<T>(Traits::kGuardFloor);
  half_pi_margin_ = Cast<T>(0.5 * std::numbers::pi - 1e-3);
  along_collective_ = c.front_pair == FrontPairRule::kAlongCollective;
  thrust_may_rise_ = c.airmode == Airmode::kRollPitch;
  newton_iterations_ = c.newton_iterations;
  passes_ = c.desaturation_passes;
}

template <typename T>
std::array<T, 4> ControlAllocator<T>::CalcRotorWrench(const std::array<T, 3>& thrust_N,
                                                      const T& tilt0_rad,
                                                      const T& tilt1_rad) const noexcept {
  using std::cos;
  using std::sin;
  const T v0 = thrust_N[0] * cos(tilt0_rad), v1 = thrust_N[1] * cos(tilt1_rad);
  const T d = thrust_N[0] * sin(tilt0_rad) - thrust_N[1] * sin(tilt1_rad);
  const T t2 = thrust_N[2];
  return {v0 + v1 + cg_ * t2, h_ * (v0 - v1) - k_ * d + ax_ * t2, l2_ * (v0 + v1) - ly_ * t2,
          h_ * d + k_ * (v0 - v1) + lz_ * t2};
}

template <typename T>
std::array<T, 4> ControlAllocator<T>::CalcProducedWrench(const AllocationOutput<T>& out,
                                                         const T& airspeed_m_s) const noexcept {
  const std::array<T, 3> thrust{kf_ * out.rotor_speed_rad_s[0] * out.rotor_speed_rad_s[0],
                                kf_ * out.rotor_speed_rad_s[1] * out.rotor_speed_rad_s[1],
                                kf_ * out.rotor_speed_rad_s[2] * out.rotor_speed_rad_s[2]};
  std::array<T, 4> w = CalcRotorWrench(thrust, out.tilt_rad[0], out.tilt_rad[1]);
  T va = airspeed_m_s;
  if (!IsLess(Abs(va), finite_limit_)) va = T(0);
  va = Clamp(va, T(0), cap_airspeed_);
  const T q = half_rho_ * va * va;
  const T de = T(0.5) * (out.elevon_rad[0] + out.elevon_rad[1]);
  const T da = T(0.5) * (out.elevon_rad[0] - out.elevon_rad[1]);
  w[1] += q * roll_auth_ * da;
  w[2] += q * pitch_auth_ * de;
  w[3] += q * yaw_auth_ * da;
  return w;
}

template <typename T>
typename ControlAllocator<T>::Rotors ControlAllocator<T>::Solve(const std::array<T, 4>& v,
                                                                const T& ca, const T& sa,
                                                                const Rotors& start,
                                                                bool cold) const noexcept {
  using std::cos;
  using std::sin;
  const auto row = [&](int r) {
    return ainv_[r][0] * v[0] + ainv_[r][1] * v[1] + ainv_[r][2] * v[2] + ainv_[r][3] * v[3];
  };
  const T v0 = row(0), v1 = row(1), d = row(3);
  Rotors x = start;
  x.thrust_N[2] = row(2);  // exact: T_2 is linear in the demand
  if (cold) {
    // The exact solution for T_0, T_1 at delta = start.delta; from delta = 0 the first
    // Newton step below is then the small-angle (linearised) solution.
    const T cd = cos(x.delta), sd = sin(x.delta);
    T c0 = ca * cd - sa * sd, c1 = ca * cd + sa * sd;
    if (IsLess(Abs(c0), cos_guard_)) c0 = IsLess(c0, T(0)) ? T(-cos_guard_) : cos_guard_;
    if (IsLess(Abs(c1), cos_guard_)) c1 = IsLess(c1, T(0)) ? T(-cos_guard_) : cos_guard_;
    x.thrust_N[0] = v0 / c0;
    x.thrust_N[1] = v1 / c1;
  }
  for (int it = 0; it < newton_iterations_; ++it) {
    // cos/sin of a_c +- delta by the angle-sum identities: one sin/cos pair per iteration.
    const T cd = cos(x.delta), sd = sin(x.delta);
    const T c0 = ca * cd - sa * sd, s0 = sa * cd + ca * sd;
    const T c1 = ca * cd + sa * sd, s1 = sa * cd - ca * sd;
    const T t0 = x.thrust_N[0], t1 = x.thrust_N[1];
    // Residual of (T_0 cos a_0, T_1 cos a_1, T_0 sin a_0 - T_1 sin a_1) = (V_0, V_1, D).
    const T r0 = t0 * c0 - v0, r1 = t1 * c1 - v1, r2 = t0 * s0 - t1 * s1 - d;
    // Jacobian [[c0, 0, -T0 s0], [0, c1, T1 s1], [s0, -s1, T0 c0 + T1 c1]]; its
    // determinant is T0 c1 + T1 c0 and its inverse adj/det (rows T0, T1, delta).
    T det = t0 * c1 + t1 * c0;
    if (IsLess(Abs(det), det_min_)) det = IsLess(det, T(0)) ? T(-det_min_) : det_min_;
    const T inv = T(1) / det;
    const T dt0 = ((t0 * c0 * c1 + t1) * r0 + t0 * s0 * s1 * r1 + t0 * s0 * c1 * r2) * inv;
    const T dt1 = (t1 * s0 * s1 * r0 + (t0 + t1 * c0 * c1) * r1 - t1 * c0 * s1 * r2) * inv;
    const T dd = (c0 * s1 * r1 - c1 * s0 * r0 + c0 * c1 * r2) * inv;
    x.thrust_N[0] = t0 - dt0;
    x.thrust_N[1] = t1 - dt1;
    x.delta = Clamp(T(x.delta - dd), T(-newton_delta_cap_), newton_delta_cap_);
  }
  // The residual left, for the choice between cold starts.
  const T cd = cos(x.delta), sd = sin(x.delta);
  const T c0 = ca * cd - sa * sd, s0 = sa * cd + ca * sd;
  const T c1 = ca * cd + sa * sd, s1 = sa * cd - ca * sd;
  x.residual = Abs(T(x.thrust_N[0] * c0 - v0)) + Abs(T(x.thrust_N[1] * c1 - v1)) +
               Abs(T(x.thrust_N[0] * s0 - x.thrust_N[1] * s1 - d));
  return x;
}

template <typename T>
typename ControlAllocator<T>::Mat4 ControlAllocator<T>::Sensitivity(const Rotors& x, const T& ca,
                                                                    const T& sa) const noexcept {
  using std::cos;
  using std::sin;
  const T cd = cos(x.delta), sd = sin(x.delta);
  const T c0 = ca * cd - sa * sd, s0 = sa * cd + ca * sd;
  const T c1 = ca * cd + sa * sd, s1 = sa * cd - ca * sd;
  const T t0 = x.thrust_N[0], t1 = x.thrust_N[1];
  T det = t0 * c1 + t1 * c0;
  if (IsLess(Abs(det), det_min_)) det = IsLess(det, T(0)) ? T(-det_min_) : det_min_;
  const T inv = T(1) / det;
  // d(T0, T1, delta)/d(V0, V1, D): the Jacobian's inverse, as in Solve.
  const T m[3][3] = {{(t0 * c0 * c1 + t1) * inv, t0 * s0 * s1 * inv, t0 * s0 * c1 * inv},
                     {t1 * s0 * s1 * inv, (t0 + t1 * c0 * c1) * inv, -t1 * c0 * s1 * inv},
                     {-c1 * s0 * inv, c0 * s1 * inv, c0 * c1 * inv}};
  Mat4 s{};
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 3; ++i) {
      const T val = m[i][0] * ainv_[0][j] + m[i][1] * ainv_[1][j] + m[i][2] * ainv_[3][j];
      s[i == 2 ? 3 : i][j] = val;
    }
    s[2][j] = ainv_[2][j];
  }
  return s;
}

template <typename T>
bool ControlAllocator<T>::WithinLimits(const Rotors& x, const T& d_lo,
                                       const T& d_hi) const noexcept {
  for (const T& t : x.thrust_N) {
    if (IsLess(t, T(-slack_t_)) || IsLess(T(t_max_ + slack_t_), t)) return false;
  }
  return !IsLess(x.delta, T(d_lo - slack_angle_)) && !IsLess(T(d_hi + slack_angle_), x.delta);
}

template <typename T>
T ControlAllocator<T>::Violation(const Rotors& x, const T& d_lo, const T& d_hi) const noexcept {
  T v(0);
  for (const T& t : x.thrust_N) v += Max(T(-t), T(0)) + Max(T(t - t_max_), T(0));
  // delta's excess weighted so that the full tilt_diff range counts as one rotor range.
  return v + (Max(T(d_lo - x.delta), T(0)) + Max(T(x.delta - d_hi), T(0))) * angle_weight_;
}

template <typename T>
typename ControlAllocator<T>::Rotors ControlAllocator<T>::ColdSolve(const std::array<T, 4>& v,
                                                                    const T& ca, const T& sa,
                                                                    const T& d_lo,
                                                                    const T& d_hi) const noexcept {
  using std::cos;
  using std::sin;
  // Eliminating T_i = V_i / cos a_i leaves one smooth scalar equation in delta,
  //   G(delta) = V_0 sin a_0 cos a_1 - V_1 sin a_1 cos a_0 - D cos a_0 cos a_1 = 0,
  // whose roots are the front system's. Once a tilt can pass 90 deg (a_c above ~75 deg
  // with a large delta, or a rotor near zero thrust) it has more than one root in the
  // window and a Newton iteration from delta = 0 can settle on an unphysical one (a
  // negative thrust). So: bracket the roots on kScan intervals of [d_lo, d_hi], refine each
  // by kIllinois steps of the Illinois regula falsi, polish by the 3x3 Newton, and keep the
  // converged root with the least limit violation. Without a root in the window (the
  // demand needs delta beyond its limits) the Newton iteration starts from the linearised
  // solution (delta = 0), the point the desaturation then works from.
  constexpr int kScan = 8;
  constexpr int kIllinois = 8;
  const auto row = [&](int r) {
    return ainv_[r][0] * v[0] + ainv_[r][1] * v[1] + ainv_[r][2] * v[2] + ainv_[r][3] * v[3];
  };
  const T v0 = row(0), v1 = row(1), t2 = row(2), d = row(3);
  struct Trig {
    T c0, s0, c1, s1;
  };
  const auto trig = [&](const T& delta) {
    const T cd = cos(delta), sd = sin(delta);
    return Trig{ca * cd - sa * sd, sa * cd + ca * sd, ca * cd + sa * sd, sa * cd - ca * sd};
  };
  const auto g = [&](const T& delta) {
    const Trig t = trig(delta);
    return v0 * t.s0 * t.c1 - v1 * t.s1 * t.c0 - d * t.c0 * t.c1;
  };
  Rotors best;
  bool have = false, best_converged = false;
  T best_violation(0);
  const auto consider = [&](const Rotors& x) {
    const bool converged = !IsLess(converged_residual_, x.residual);
    const T violation = Violation(x, d_lo, d_hi);
    bool better = !have;
    if (have && converged != best_converged) better = converged;
    if (have && converged == best_converged) {
      better = IsLess(violation, best_violation) ||
               (!IsLess(best_violation, violation) && IsLess(x.residual, best.residual));
    }
    if (better) {
      best = x;
      best_converged = converged;
      best_violation = violation;
      have = true;
    }
  };
  const T step = (d_hi - d_lo) / static_cast<T>(kScan);
  T a = d_lo, fa = g(a);
  for (int j = 1; j <= kScan && IsLess(tiny_, step); ++j) {
    const T b0 = d_lo + step * static_cast<T>(j), fb0 = g(b0);
    if (IsLess(T(0), fa) != IsLess(T(0), fb0)) {
      // Illinois regula falsi on [a, b0].
      T lo = a, flo = fa, hi = b0, fhi = fb0;
      int side = 0;
      for (int it = 0; it < kIllinois && IsLess(tiny_, Abs(T(fhi - flo))); ++it) {
        const T m = (lo * fhi - hi * flo) / (fhi - flo), fm = g(m);
        if (IsLess(T(0), fm) == IsLess(T(0), fhi)) {
          hi = m;
          fhi = fm;
          if (side == -1) flo *= T(0.5);
          side = -1;
        } else {
          lo = m;
          flo = fm;
          if (side == 1) fhi *= T(0.5);
          side = 1;
        }
      }
      const T root = IsLess(tiny_, Abs(T(fhi - flo))) ? T((lo * fhi - hi * flo) / (fhi - flo))
                                                      : T(T(0.5) * (lo + hi));
      // Thrusts at the root: V_i / cos a_i, except that the rotor nearer 90 deg (|cos| below
      // 1/2 and below the other's) takes its thrust from the D equation instead.
      const Trig t = trig(root);
      Rotors x;
      x.delta = root;
      x.thrust_N[2] = t2;
      if (!IsLess(Abs(t.c0), Abs(t.c1))) {
        x.thrust_N[0] = v0 / t.c0;
        x.thrust_N[1] =
            IsLess(Abs(t.c1), T(0.5)) ? T((x.thrust_N[0] * t.s0 - d) / t.s1) : T(v1 / t.c1);
      } else {
        x.thrust_N[1] = v1 / t.c1;
        x.thrust_N[0] =
            IsLess(Abs(t.c0), T(0.5)) ? T((d + x.thrust_N[1] * t.s1) / t.s0) : T(v0 / t.c0);
      }
      x.residual = Abs(T(x.thrust_N[0] * t.c0 - v0)) + Abs(T(x.thrust_N[1] * t.c1 - v1)) +
                   Abs(T(x.thrust_N[0] * t.s0 - x.thrust_N[1] * t.s1 - d));
      consider(x);
      consider(Solve(v, ca, sa, x, false));
    }
    a = b0;
    fa = fb0;
  }
  if (!have) {
    Rotors start;
    return Solve(v, ca, sa, start, true);
  }
  return best;
}

template <typename T>
typename ControlAllocator<T>::Rotors ControlAllocator<T>::FrozenDeltaSolve(
    const std::array<T, 4>& demand, const std::array<T, 3>& share, const T& ac,
    const T& delta) const noexcept {
  using std::cos;
  using std::sin;
  // At a fixed delta the map (T0, T1, T2) -> (thrust, Mx, My) is linear: columns
  // (c0, h c0 - k s0, L2 c0), (c1, -h c1 + k s1, L2 c1), (cg, ax, -ly).
  const T a0 = ac + delta, a1 = ac - delta;
  const T c0 = cos(a0), s0 = sin(a0), c1 = cos(a1), s1 = sin(a1);
  const T b[3][3] = {{c0, c1, cg_},
                     {T(h_ * c0 - k_ * s0), T(k_ * s1 - h_ * c1), ax_},
                     {T(l2_ * c0), T(l2_ * c1), T(-ly_)}};
  // Inverse by cofactors.
  const T c00 = b[1][1] * b[2][2] - b[1][2] * b[2][1];
  const T c01 = b[1][2] * b[2][0] - b[1][0] * b[2][2];
  const T c02 = b[1][0] * b[2][1] - b[1][1] * b[2][0];
  T det = b[0][0] * c00 + b[0][1] * c01 + b[0][2] * c02;
  if (IsLess(Abs(det), det_min_)) det = IsLess(det, T(0)) ? T(-det_min_) : det_min_;
  const T inv = T(1) / det;
  const T binv[3][3] = {{c00 * inv, (b[0][2] * b[2][1] - b[0][1] * b[2][2]) * inv,
                         (b[0][1] * b[1][2] - b[0][2] * b[1][1]) * inv},
                        {c01 * inv, (b[0][0] * b[2][2] - b[0][2] * b[2][0]) * inv,
                         (b[0][2] * b[1][0] - b[0][0] * b[1][2]) * inv},
                        {c02 * inv, (b[0][1] * b[2][0] - b[0][0] * b[2][1]) * inv,
                         (b[0][0] * b[1][1] - b[0][1] * b[1][0]) * inv}};
  // T_i = binv_i0 Z + s (binv_i1 Mx_rotor + binv_i2 My_rotor): maximise s, then the Z
  // closest to the demand. (s = 0, Z = 0, T = 0 is always feasible.)
  std::array<LpRow<T>, 4> rows{};
  for (int i = 0; i < 3; ++i) {
    rows[i] = {T(0), T(binv[i][1] * share[0] + binv[i][2] * share[1]), binv[i][0], T(-lp_slack_t_),
               T(t_max_ + lp_slack_t_)};
  }
  // The thrust, at most the demand unless airmode lets it rise (0 is always allowed).
  rows[3] = {T(0), T(0), T(1), T(-cap_thrust_),
             thrust_may_rise_ ? T(cap_thrust_) : Max(T(demand[0] + lp_slack_t_), T(0))};
  T s(0);
  if (!MaxFeasibleScale(rows, tiny_, &s)) s = T(0);
  const T z = ClosestFeasibleThrust(rows, s, tiny_, demand[0]);
  Rotors x;
  for (int i = 0; i < 3; ++i) x.thrust_N[i] = rows[i].a * z + rows[i].q * s;
  x.delta = delta;
  return x;
}

template <typename T>
bool ControlAllocator<T>::AlignFrontPair(const T& ca, const T& sa,
                                         std::array<T, 3>* thrust,
                                         std::array<T, 2>* tilt) const noexcept {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  using std::tan;
  std::array<T, 2> v, h;
  for (int i = 0; i < 2; ++i) {
    v[i] = (*thrust)[i] * cos((*tilt)[i]);
    h[i] = (*thrust)[i] * sin((*tilt)[i]);
  }
  // Q_0 + Q_1 + 2 s cos(a_c) = 0; cos(a_c) >= front_cos_guard here.
  const T target = (T(v[0] + v[1]) * sa - T(h[0] + h[1]) * ca) / (T(2) * ca);
  // A rotor tilted past 90 deg (V_i < 0): the equal-offset solution stands; a force is
  // left if it has one.
  if (IsLess(v[0], T(0)) || IsLess(v[1], T(0))) return !IsLess(tol_t_, Abs(T(T(2) * ca * target)));
  // The interval of s that keeps both tilts in the servo range and both rotors at or below
  // T_max (V_i >= 0 keeps a tilt in [-90, 90] deg; at V_i = 0 the rotor pushes along +-x_b),
  // widened to contain 0 (the equal-offset solution, feasible up to round-off).
  T lo(0), hi(0);
  for (int i = 0; i < 2; ++i) {
    const T r = sqrt(Max(T(t_max_ * t_max_ - v[i] * v[i]), T(0)));
    T h_lo = -r, h_hi = r;
    if (IsLess(T(-half_pi_margin_), tilt_min_)) h_lo = Max(h_lo, T(v[i] * tan(tilt_min_)));
    if (IsLess(tilt_max_, half_pi_margin_)) h_hi = Min(h_hi, T(v[i] * tan(tilt_max_)));
    lo = i == 0 ? T(h_lo - h[i]) : Max(lo, T(h_lo - h[i]));
    hi = i == 0 ? T(h_hi - h[i]) : Min(hi, T(h_hi - h[i]));
  }
  bool clamped = false;
  const T s = Clamp(target, Min(lo, T(0)), Max(hi, T(0)), &clamped);
  for (int i = 0; i < 2; ++i) {
    const T hs = h[i] + s;
    (*thrust)[i] = Min(T(sqrt(v[i] * v[i] + hs * hs)), t_max_);
    (*tilt)[i] = Clamp(T(atan2(hs, v[i])), tilt_min_, tilt_max_);
  }
  // Left over: a force across the collective of more than the thrust tolerance.
  return !clamped || !IsLess(tol_t_, Abs(T(T(2) * ca * (target - s))));
}

template <typename T>
AllocationOutput<T> ControlAllocator<T>::Allocate(const AllocationInput<T>& in) const noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  AllocationOutput<T> out;
  std::uint32_t status = kAllocationOk;
  const UndecidedScope<T> undecided;

  // 1. Inputs: non-finite -> 0, airspeed >= 0, a_c into the tilt range, demand capped.
  const auto finite = [&](const T& v) { return IsLess(Abs(v), finite_limit_); };
  std::array<T, 4> demand{in.thrust_N, in.moment_Nm[0], in.moment_Nm[1], in.moment_Nm[2]};
  for (T& d : demand) {
    if (!finite(d)) {
      d = T(0);
      status |= kInputInvalid;
    }
  }
  T ac = in.collective_tilt_rad, va = in.airspeed_m_s;
  if (!finite(ac)) {
    ac = T(0);
    status |= kInputInvalid;
  }
  if (!finite(va)) {
    va = T(0);
    status |= kInputInvalid;
  }
  va = Clamp(va, T(0), cap_airspeed_);
  bool tilt_clamped = false;
  ac = Clamp(ac, tilt_min_, tilt_max_, &tilt_clamped);
  if (tilt_clamped) status |= kCollectiveTiltClamped;
  const std::array<T, 4> dem{Clamp(demand[0], T(-cap_thrust_), cap_thrust_),
                             Clamp(demand[1], T(-cap_moment_), cap_moment_),
                             Clamp(demand[2], T(-cap_moment_), cap_moment_),
                             Clamp(demand[3], T(-cap_moment_), cap_moment_)};
  const T ca = cos(ac), sa = sin(ac);
  const bool fixed_wing = IsLess(ca, cos_guard_);
  if (fixed_wing) status |= kFixedWingGuard;

  // 2. Elevons: the share beta of roll and pitch, within the diamond |de| + |da| <= e_max
  // (scaled along the demanded direction).
  const T q = half_rho_ * va * va;
  const T ka = q * roll_auth_, ke = q * pitch_auth_, kn = q * yaw_auth_;
  const T beta = fixed_wing ? T(1) : Clamp(T((va - v_blend_) * inv_blend_span_), T(0), T(1));
  T da(0), de(0);
  if (IsLess(auth_min_, Abs(ka))) da = beta * dem[1] / ka;
  if (IsLess(auth_min_, Abs(ke))) de = beta * dem[2] / ke;
  const T sum = Abs(da) + Abs(de);
  if (IsLess(e_max_, sum)) {
    const T f = e_max_ / sum;
    da *= f;
    de *= f;
  }
  const std::array<T, 3> surface{ka * da, ke * de, kn * da};

  // 3. Rotors: the rest of the demand, with the stated priority when saturated.
  const T d_lo = Max(Max(T(-diff_max_), T(tilt_min_ - ac)), T(ac - tilt_max_));
  const T d_hi = Min(Min(diff_max_, T(tilt_max_ - ac)), T(ac - tilt_min_));
  Rotors x;
  if (!fixed_wing) {
    const std::array<T, 3> share{dem[1] - surface[0], dem[2] - surface[1], dem[3] - surface[2]};
    std::array<T, 4> v{dem[0], share[0], share[1], share[2]};
    x = ColdSolve(v, ca, sa, d_lo, d_hi);
    if (!WithinLimits(x, d_lo, d_hi)) {
      // How far yaw may move the thrust (roll and pitch may move it without limit).
      const T band = yaw_thrust_band_ * Abs(dem[0]);
      for (int pass = 0; pass < passes_; ++pass) {
        // The map linearised at x: unknown_i = c_i + a_i Z + b_i s_rp + e_i Mz_rotor, with
        // the rotors' roll/pitch share scaled by s_rp and their yaw Mz_rotor = s_yaw share.
        const Mat4 sens = Sensitivity(x, ca, sa);
        const std::array<T, 4> x0{x.thrust_N[0], x.thrust_N[1], x.thrust_N[2], x.delta};
        std::array<T, 4> c{}, a{}, b{}, e{}, lo{}, hi{};
        for (int i = 0; i < 4; ++i) {
          c[i] = x0[i] -
                 (sens[i][0] * v[0] + sens[i][1] * v[1] + sens[i][2] * v[2] + sens[i][3] * v[3]);
          a[i] = sens[i][0];
          b[i] = sens[i][1] * share[0] + sens[i][2] * share[1];
          e[i] = sens[i][3];
          // Each LP's feasibility tolerance (16 epsilon of the range): at a maximised scale
          // the feasible thrust set is a single point, which round-off must not empty.
          lo[i] = i < 3 ? T(-lp_slack_t_) : T(d_lo - lp_slack_angle_);
          hi[i] = i < 3 ? T(t_max_ + lp_slack_t_) : T(d_hi + lp_slack_angle_);
        }
        // Stage 1, roll/pitch first: the largest s_rp with the rotors' yaw share at zero and
        // the thrust free (delta's row left out: yaw is not yet asked for), and the thrust
        // closest to the demand there. (Holding the yaw at zero rather than where it is
        // keeps the result independent of the path the passes took.)
        // (Row 4: the thrust, at most the demand unless airmode lets it rise.)
        const T z_cap = thrust_may_rise_ ? T(cap_thrust_) : T(dem[0] + lp_slack_t_);
        std::array<LpRow<T>, 4> rp{};
        for (int i = 0; i < 3; ++i) rp[i] = {c[i], b[i], a[i], lo[i], hi[i]};
        rp[3] = {T(0), T(0), T(1), T(-cap_thrust_), z_cap};
        T s_rp(0);
        const bool rp_ok = MaxFeasibleScale(rp, tiny_, &s_rp);
        // A reduced s_rp sits at a vertex where the feasible thrust is a single point;
        // backing it off by 64 epsilon keeps stage 2 from losing that point to round-off.
        if (IsLess(s_rp, T(1))) s_rp *= T(1) - rp_backoff_;
        const T z_rp = rp_ok ? ClosestFeasibleThrust(rp, s_rp, tiny_, dem[0]) : dem[0];
        // Stage 2, yaw: the largest s_yaw in [0, 1] with delta's row, roll/pitch at s_rp and
        // the thrust within +-band of stage 1's; then the thrust closest to the demand.
        std::array<LpRow<T>, 5> yw{};
        for (int i = 0; i < 4; ++i) {
          yw[i] = {T(c[i] + b[i] * s_rp), T(e[i] * share[2]), a[i], lo[i], hi[i]};
        }
        yw[4] = {T(0), T(0), T(1), T(z_rp - band), Min(T(z_rp + band), z_cap)};
        T s_yaw(0);
        if (!rp_ok || !MaxFeasibleScale(yw, tiny_, &s_yaw)) {
          // No yaw share in [0, 1] fits this linearisation within the band, not even zero
          // (delta cannot cancel the rear cant's yaw, or x is far outside the limits): yaw
          // abandoned, delta frozen at its limit, the exactly linear thrust/roll/pitch
          // problem solved. The next pass linearises at this in-limits point.
          x = FrozenDeltaSolve(dem, share, ac, Clamp(x.delta, d_lo, d_hi));
          v = CalcRotorWrench(x.thrust_N, T(ac + x.delta), T(ac - x.delta));
          continue;
        }
        const T z = ClosestFeasibleThrust(yw, s_yaw, tiny_, dem[0]);
        v = {z, s_rp * share[0], s_rp * share[1], s_yaw * share[2]};
        x = Solve(v, ca, sa, x, false);
      }
    }
    // The solve and the passes are iterative: in rare, far-saturated cases the result
    // breaks the stated priorities (measured over 20,000 random demands up to 250 N and
    // +-80 N m: 20 reversed the roll/pitch, some raised the thrust by tens of N, with the
    // cold solve converged on no root or the passes' linearisation far off). Then the
    // exactly linear solution at the frozen delta is taken: roll/pitch scaled in the
    // demanded direction, the thrust within its cap, yaw abandoned.
    const std::array<T, 3> clamped{Clamp(x.thrust_N[0], T(0), t_max_), Clamp(x.thrust_N[1], T(0), t_max_),
                                   Clamp(x.thrust_N[2], T(0), t_max_)};
    const T dc = Clamp(x.delta, d_lo, d_hi);
    const std::array<T, 4> w = CalcRotorWrench(clamped, T(ac + dc), T(ac - dc));
    const bool reversed = IsLess(w[1] * share[0] + w[2] * share[1], T(0));
    const bool raised = !thrust_may_rise_ && IsLess(T(dem[0] + tol_shortfall_), w[0]);
    if (reversed || raised) x = FrozenDeltaSolve(dem, share, ac, dc);
  } else {
    // Fixed-wing guard with a forward-thrust demand: the front pair pushes along (nearly)
    // +x_b. Its yaw at a_0 = a_1 = a_c is Mz = (h sin a_c + k cos a_c)(T_0 - T_1) (the rotor
    // map of the file comment with D = (T_0 - T_1) sin a_c, V_0 - V_1 = (T_0 - T_1) cos a_c);
    // it takes the yaw the elevons leave, then the sum gives the forward thrust as far as the
    // rotor limits allow (yaw before forward thrust). The rear rotor stays off.
    T fwd = in.forward_thrust_N;
    if (!finite(fwd)) {
      fwd = T(0);
      status |= kInputInvalid;
    }
    if (IsLess(T(0), fwd)) {
      // The differential's roll, (h cos a_c - k sin a_c)(T_0 - T_1), is given back to the
      // ailerons, whose yaw kn da changes the differential: the 2x2 linear system
      //   arm diff + kn da = Mz,   ka da + roll_arm diff = beta Mx
      // solved in closed form, then the aileron kept inside the elevon diamond.
      const T arm = h_ * sa + k_ * ca, roll_arm = h_ * ca - k_ * sa;
      T diff(0);
      if (IsLess(tiny_, Abs(arm))) {
        if (IsLess(auth_min_, Abs(ka))) {
          const T det = ka * arm - roll_arm * kn;
          if (IsLess(tiny_, Abs(det))) da = (beta * dem[1] * arm - roll_arm * dem[3]) / det;
          const T room = Max(T(e_max_ - Abs(de)), T(0));
          da = Clamp(da, T(-room), room);
        }
        diff = Clamp(T((dem[3] - kn * da) / arm), T(-t_max_), t_max_);
      }
      const T sum = Clamp(fwd, Abs(diff), T(T(2) * t_max_ - Abs(diff)));
      x.thrust_N = {T(T(0.5) * (sum + diff)), T(T(0.5) * (sum - diff)), T(0)};
      // Below 90 deg the pair's -z_b component sum cos(a_c), ahead of the CG, pitches the nose
      // up by L2 sum cos(a_c): the elevator takes it back (within the diamond).
      if (IsLess(auth_min_, Abs(ke))) {
        const T room = Max(T(e_max_ - Abs(da)), T(0));
        de = Clamp(T((beta * dem[2] - l2_ * sum * ca) / ke), T(-room), room);
      }
    }
  }

  // 4. Outputs, clamped to their limits (removes round-off and any unconverged remainder),
  // then the front pair's redundant degree of freedom (file comment).
  std::array<T, 3> thrust;
  for (int i = 0; i < 3; ++i) thrust[i] = Clamp(x.thrust_N[i], T(0), t_max_);
  const T delta = Clamp(x.delta, d_lo, d_hi);
  out.tilt_rad = {Clamp(T(ac + delta), tilt_min_, tilt_max_),
                  Clamp(T(ac - delta), tilt_min_, tilt_max_)};
  // Each tilt's own offset window (d_lo, d_hi is the window both a_c +- delta satisfy).
  out.delta_rad = delta;
  if (!IsLess(delta, T(d_hi - tol_angle_)) || !IsLess(T(d_lo + tol_angle_), delta)) {
    status |= kTiltDiffAtLimit;
  }
  if (along_collective_ && !fixed_wing && !AlignFrontPair(ca, sa, &thrust, &out.tilt_rad)) {
    status |= kFrontPairForceLeft;
  }
  for (int i = 0; i < 3; ++i) {
    out.rotor_speed_rad_s[i] = Clamp(T(sqrt(thrust[i] * inv_kf_)), T(0), w_max_);
    if (!IsLess(thrust[i], T(t_max_ - tol_t_))) status |= kRotorAtMax;
    if (!IsLess(tol_t_, thrust[i])) status |= kRotorAtZero;
  }
  out.elevon_rad = {Clamp(T(de + da), T(-e_max_), e_max_), Clamp(T(de - da), T(-e_max_), e_max_)};
  if (!IsLess(Abs(out.elevon_rad[0]), T(e_max_ - tol_angle_)) ||
      !IsLess(Abs(out.elevon_rad[1]), T(e_max_ - tol_angle_))) {
    status |= kElevonAtLimit;
  }

  // 5. What the outputs produce, and what was not achieved.
  out.achieved = CalcProducedWrench(out, va);
  for (int i = 0; i < 4; ++i) out.shortfall[i] = demand[i] - out.achieved[i];
  if (IsLess(tol_shortfall_, out.shortfall[0])) status |= kThrustReduced;
  if (IsLess(out.shortfall[0], T(-tol_shortfall_))) status |= kThrustRaised;
  if (IsLess(tol_shortfall_, Abs(out.shortfall[1])) ||
      IsLess(tol_shortfall_, Abs(out.shortfall[2]))) {
    status |= kRollPitchReduced;
  }
  if (IsLess(tol_shortfall_, Abs(out.shortfall[3]))) status |= kYawReduced;
  if (undecided.Raised()) status |= kAllocationUndecided;
  out.status = status;
  return out;
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class ControlAllocator)

}  // namespace tricert::controller
