#pragma once
/// @file
/// Control allocation of the tilt-rotor tricopter (issue 3; doc 01 s3, s8): from the
/// controller's total thrust u1 along -z_b and its body moments (Mx, My, Mz) to the three
/// rotor speeds, the two front tilts and the two elevons. Written once for every scalar T;
/// Allocate and CalcProducedWrench are noexcept, allocation-free and compile freestanding.
///
/// Conventions (fixed, shared with the full plant, model/full_plant.h): body FRD at the CG.
/// Rotor 0 front left at (L2, -L1/2, 0), rotor 1 front right at (L2, +L1/2, 0), rotor 2
/// rear at (-L3, 0, 0). Thrust T_i = kf w_i^2 along d_i: front d_i = (sin a_i, 0, -cos a_i),
/// rear d_2 = (0, sin g3, -cos g3) (cant in y-z) or (sin g3, 0, -cos g3) (cant in x-z).
/// Moment of rotor i: r_i x T_i d_i - s_i (km/kf) T_i d_i with spins s = (+1, -1, +1).
/// Front tilts a_0 = a_c + delta, a_1 = a_c - delta. Elevons e_L = de + da, e_R = de - da
/// (trailing edge down positive); surface moments q S (b cl_da da, c cm_de de, b cn_da da).
///
/// The rotor map, written out (h = L1/2, k = km/kf, V_i = T_i cos a_i, H_i = T_i sin a_i,
/// D = H_0 - H_1; for the y-z cant ax = 0, ly = L3 cos g3 + k sin g3, lz = k cos g3 -
/// L3 sin g3; for the x-z cant ax = -k sin g3, ly = L3 cos g3, lz = k cos g3):
///
///   thrust = V_0 + V_1 + cos(g3) T_2           Mx = h (V_0 - V_1) - k D + ax T_2
///   My     = L2 (V_0 + V_1) - ly T_2           Mz = h D + k (V_0 - V_1) + lz T_2
///
/// It is linear in w = (V_0, V_1, T_2, D) with a constant matrix, whatever the tilts: the
/// whole nonlinearity is the front pair's (T_0, T_1, delta) -> (V_0, V_1, D) at a given a_c.
/// So a solve is exact in two steps: w = A^-1 (thrust, M) in closed form (A^-1 computed once
/// on the host), then a fixed number of Newton iterations on the 3x3 front system, whose
/// Jacobian has the determinant T_0 cos a_1 + T_1 cos a_0 and whose inverse is written out
/// by hand (Cramer). Newton on the full 4x4 map would take the same steps (A is constant).
/// The iteration converges quadratically from the linearised solution (delta = 0,
/// T_i = V_i / cos a_c; the first step is the small-angle solution). But once a tilt can
/// pass 90 deg (a_c above ~75 deg with a large delta, or a rotor near zero thrust) the
/// front system has more than one root in the delta window and the plain iteration can
/// settle on an unphysical one (a negative thrust). So a solve from scratch first brackets
/// the roots of the equivalent scalar equation in delta over the window, refines each by
/// regula falsi and polishes it by the Newton iteration, keeping the converged root with
/// the least limit violation; the linearised start is used when there is no root in the
/// window. Measured over attainable demands (the forward map of random in-limit settings):
/// none of 191,615 with a_c in [-30, 75] deg is missed; above 75 deg a demand that needs a
/// front tilt within ~0.5 deg of 90 deg can be (0.07 % of them at 75-80 deg, 0.35 % at
/// 80-85, 0.9 % at 85-89.4 miss by more than 1 mN or 1 mN m), and the miss is reported as
/// a shortfall like any other.
///
/// The front pair's force. The map above sees the tilts only through V_0, V_1 and D, so
/// H_0 and H_1 may move together, H_i -> H_i + s, with the thrust and the three moments
/// unchanged: that is the pair's force along p = (cos a_c, 0, sin a_c), perpendicular to the
/// collective direction, Q_0 + Q_1 with Q_i = H_i cos a_c - V_i sin a_c. The solve and the
/// desaturation below work with equal and opposite offsets (a_c + delta, a_c - delta), which
/// leaves Q_0 + Q_1 = (T_0 - T_1) sin(delta) (a_c = 0): with the rear cant's trim delta of
/// 12.5 deg a roll moment Mx becomes a body x force of about 0.05 m/s^2 per N m, and with the
/// cant's side force from pitch (T_2 sin g3: -0.045 m/s^2 per N m) it closes a loop pitch ->
/// y -> roll -> x -> pitch through the position channels whose gain grows as w^4 (measured
/// at hover trim: the linearised closed loop of paper_case1_full_hover had a pair at
/// +2.15 +- 9.4i 1/s with the observers fed the thrust axis, -0.64 +- 6.8i with the rule
/// below; tests/sim/hover_linearization_test.cc). So with
/// front_pair = kAlongCollective (the default) the allocation then sets s so that Q_0 + Q_1 = 0,
/// in closed form, s clamped into the interval that keeps each tilt within the servo range
/// [tilt_min, tilt_max] and each rotor within T_max (s = 0, the equal-offset solution, is
/// always in it; a lightly loaded rotor may tilt to 90 deg, so the tilts may differ by more
/// than 2 tilt_diff_max, which bounds the solve's delta, AllocationOutput::delta_rad): the
/// thrust, the moments, the shortfall and the attainable set (which the equal-offset family
/// spans) are unchanged, only the parasitic force goes; kRotorAtMax / kRotorAtZero describe
/// the realigned thrusts, and kFrontPairForceLeft says a limit left a force.
///
/// Blending with airspeed (chosen over a weighted pseudo-inverse because its effect can be
/// stated in one line and tested): the elevons are asked for the share
/// beta = clamp((Va - V_blend) / (V_trans - V_blend), 0, 1) of the roll and pitch demand
/// (PX4's VT_ARSP_BLEND / VT_ARSP_TRANS defaults 8 and 10 m/s), their authority scaling with
/// q = rho Va^2 / 2; the rotors are asked for the rest, including what the elevons could not
/// give at their limits and the elevons' yaw. So the rotors' share of roll and pitch goes
/// from all below V_blend to none above V_trans when the elevons can carry the demand, and
/// the demand is met whenever rotors and elevons together can meet it. (PX4 hands attitude
/// to the fixed-wing controller outright; here one BLF attitude loop runs through the
/// transition, doc 01 s8, so the rotors keep filling in rather than let the loop saturate.)
///
/// Saturation, with the STATED PRIORITY roll/pitch > yaw > thrust, yaw's claim on the thrust
/// bounded (PX4's sequential desaturation, ControlAllocationSequentialDesaturation: roll and
/// pitch first, then yaw, which may cut the thrust by up to 15 % of the range,
/// MINIMUM_YAW_MARGIN; Durham 1993 for the attainable moment set): when a rotor would leave
/// [0, w_max] or delta its range, first the thrust is lowered (and, with airmode =
/// kRollPitch as PX4's MC_AIRMODE = 1, also raised) with the moments kept: without limit for
/// roll and pitch, within yaw_thrust_band x |demand| for yaw; if that does not
/// do it, the rotors' yaw share is scaled down (toward zero yaw from the rotors); if roll
/// and pitch cannot be kept at any thrust, the rotors' roll/pitch share is scaled down
/// (direction kept; maximised with the rotors' yaw share at zero, which keeps the answer
/// independent of the iteration's path), and then as much yaw is restored as fits. Each stage is a
/// two-variable LP (a scale and the thrust, by Fourier-Motzkin elimination of the thrust)
/// on the map linearised at the current solution; the exact map is re-solved at the chosen
/// demand, and this is repeated a fixed number of passes (a sequential-LP iteration: the
/// active limits settle and the linearisation error vanishes quadratically). If delta
/// cannot give even zero yaw (the tilt range leaves it no room to cancel the rear cant's
/// yaw), or the first linearisation is taken far outside the limits, that pass freezes
/// delta at its limit and solves the then exactly linear thrust/roll/pitch problem with yaw
/// abandoned; the next pass linearises there. The outputs are finally clamped to
/// their limits (removing round-off) and `achieved` is the forward map of the clamped
/// outputs: shortfall = demand - achieved is exact, whatever happened before.
///
/// Guards (never NaN): non-finite inputs are replaced by 0 (kInputInvalid); finite demands
/// beyond 100x the vehicle's authority are capped inside the solve (the shortfall is still
/// against the demand as given); a_c is clamped into [tilt_min, tilt_max]; Va = 0 gives the
/// elevons no authority and no share. When cos(a_c) < front_cos_guard the front rotors
/// point (nearly) along x_b: no rotor -z_b thrust can be balanced in pitch, so the rotors are
/// left at zero speed, delta = 0, the elevons take the whole moment demand as far as q
/// allows, and the thrust shortfall is reported (kFixedWingGuard). The cruise propulsion
/// command is the fixed-wing outer loop's (controller/transition_manager.h): in the guard a
/// forward_thrust_N > 0 spins the two front rotors for it, with their differential thrust
/// taking the yaw the elevons cannot give.

#include <array>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "common/range.h"
#include "controller/status.h"
#include "model/vehicle_params.h"

namespace tricert::model {
struct VehicleParams;
}  // namespace tricert::model

namespace tricert::controller {

/// The plane of the rear rotor's cant: the plant's own enum (one definition).
using RearCantPlane = model::RearCantPlane;

/// Whether the allocation may raise the thrust to keep the moments (AllocationConfig).
enum class Airmode { kDisabled, kRollPitch };

/// How the allocation uses the front pair's redundant degree of freedom (AllocationConfig).
enum class FrontPairRule { kAlongCollective, kEqualTilts };

/// Host-side configuration of the allocation. Sources: "T2" = the paper's Table 2 (through
/// model::VehicleParams); "doc01 sN"; "B&M E.2" = Beard & McLain, "Small Unmanned
/// Aircraft" (2012), appendix E, Table E.2 (Aerosonde), the set model/aerodynamics.h uses.
struct AllocationConfig {
  // Geometry and rotors (FromVehicle fills these from model::VehicleParams).
  double front_rotor_spacing_m{1.0};   ///< L1 [m], > 0. T2.
  double front_rotor_offset_m{0.350};  ///< L2, front pair ahead of the CG [m], > 0. T2.
  double rear_rotor_offset_m{0.532};   ///< L3, rear rotor behind the CG [m], > 0. T2.
  double rear_cant_rad{0.349065850};   ///< g3, rear cant [rad], in (-pi/2, pi/2). T2.
  RearCantPlane rear_cant_plane{RearCantPlane::kYZ};  ///< doc01 s2 default.
  double thrust_coeff_N_s2{8.017e-5};                 ///< kf [N/(rad/s)^2], > 0. T2.
  double torque_coeff_Nm_s2{1.6606e-6};               ///< km [N m/(rad/s)^2], >= 0. T2.
  double rotor_max_thrust_N{75.0};                    ///< kf w_max^2 [N], > 0. doc01 s8.

  // Tilts (documented defaults, doc01 s8's independent model; the plant will carry them).
  double tilt_min_rad{-30.0 * std::numbers::pi / 180.0};  ///< [rad], < tilt_max_rad
  double tilt_max_rad{120.0 * std::numbers::pi / 180.0};  ///< [rad]
  /// |delta| limit of the differential tilt [rad], in [0, pi/4]. Default 15 deg (issue 3).
  double tilt_diff_max_rad{15.0 * std::numbers::pi / 180.0};

  // Elevons and air.
  double elevon_max_rad{25.0 * std::numbers::pi / 180.0};  ///< |e_L|, |e_R| [rad], (0, pi/2)
  double air_density_kg_m3{1.225};                         ///< rho [kg/m^3], > 0. ISA sea level.
  double wing_area_m2{0.5746};  ///< S = span x chord [m^2], > 0. doc01 s2.
  double wing_span_m{2.6};      ///< b [m], > 0. T1.
  double mean_chord_m{0.221};   ///< c [m], > 0. T1.
  double c_ell_delta_a{0.08};   ///< roll per aileron [1/rad]. B&M E.2.
  double c_m_delta_e{-0.5};     ///< pitch per elevator [1/rad], < 0 nose down. B&M E.2.
  double c_n_delta_a{0.06};     ///< yaw per aileron [1/rad]. B&M E.2.

  // Blend (PX4 VT_ARSP_BLEND and VT_ARSP_TRANS defaults).
  double blend_airspeed_m_s{8.0};        ///< elevons start taking roll/pitch [m/s], >= 0
  double transition_airspeed_m_s{10.0};  ///< elevons asked for all of it [m/s], > blend

  /// How far the thrust may move to keep yaw, as a fraction of |thrust demand|, >= 0.
  /// Roll and pitch move the thrust without limit. Default 0.15, after PX4's mixer, which
  /// lets yaw cut the thrust by up to 15 % (MINIMUM_YAW_MARGIN). 1e12 gives the unbounded order
  /// roll/pitch > yaw > thrust, with which the hover allocation trades +61 N of thrust for
  /// +0.8 N m of yaw at the 15 deg delta limit, and cuts the thrust to zero at a_c = -20 deg
  /// (where delta cannot cancel the rear cant's yaw, zero yaw exists only at zero thrust).
  double yaw_thrust_band{0.15};
  /// May the thrust rise above the demand to keep roll and pitch (and yaw, within the
  /// band)? kRollPitch: yes, both ways, as PX4's MC_AIRMODE = 1. kDisabled (default, PX4's
  /// MC_AIRMODE default 0): the thrust is only lowered to make room, never raised, so a
  /// saturated attitude demand cannot push the vehicle up out of its altitude barrier
  /// (measured on paper_case1_full_hover at 100 Hz: raises of 40-60 N for 0.2 s took the
  /// altitude error from -0.2 to +0.6 kb, then the altitude law cut the thrust and with it
  /// every moment; issue 11's note).
  Airmode airmode{Airmode::kDisabled};

  /// The front pair's redundant degree of freedom (file comment, "The front pair's
  /// force"): kAlongCollective (default) keeps the pair's force along the collective
  /// direction whenever the limits allow; kEqualTilts gives both the same offset from a_c
  /// (a_c + delta, a_c - delta), which turns a roll demand into a force along x_b.
  FrontPairRule front_pair{FrontPairRule::kAlongCollective};

  // Guards and numerics.
  /// Below this cos(a_c) the front rotors are taken as fixed-wing (no -z_b thrust that can
  /// be balanced in pitch): rotors at zero, kFixedWingGuard. In (0, 1). Default
  /// cos(89.43 deg) = 0.01: with 75 N per rotor the rotors' pitch-balanced thrust there is
  /// 2.6 N (measured), so switching them off changes the achieved thrust by no more.
  double front_cos_guard{0.01};
  /// Fixed Newton iterations per solve, in [1, 50]. Default 10: from the cold start the
  /// iteration reaches round-off in 4 (a_c = 0), 6 (a_c = 75 deg) and 10 (a_c = 88 deg)
  /// iterations over the feasible grids of the tests (measured); the count is fixed so that
  /// the step's time is its worst case.
  int newton_iterations{10};
  /// Fixed sequential-LP passes once saturated, in [1, 20]. Default 6: the slowest case
  /// measured (delta at its limit with the thrust raised for yaw) reaches round-off in 6.
  int desaturation_passes{6};
  /// An output within this fraction of its range from a limit is reported at the limit;
  /// in [0, 0.1].
  double limit_tolerance{1e-6};
  /// A |shortfall| above this [N or N m] sets the kThrust*/kYaw*/kRollPitch* bits; >= 0.
  /// The allocator uses at least 64 epsilon(T) x 3 rotor_max_thrust (float: 2 mN).
  double shortfall_tolerance{1e-6};
};

/// The first invalid field of a config: its name, value, the accepted range and unit
/// (common/range.h); `field` is nullptr when the config is valid. Noexcept and
/// freestanding, so that the firmware can check a config too.
using AllocationConfigIssue = ConfigIssue;
AllocationConfigIssue CheckAllocationConfig(const AllocationConfig& config) noexcept;

/// Host side (defined in gains.cc): throws tricert::ConfigError for the issue of
/// CheckAllocationConfig, its field under `where` ("allocation.tilt_diff_max_rad = -0.1 rad:
/// expected a value in [0, pi/4] rad").
void ValidateOrThrow(const AllocationConfig& config, std::string_view where);

/// Host side: the config from the vehicle's parameters (geometry, rotors, tilt and elevon
/// limits, the differential tilt limit, air density, the elevon effectiveness of its
/// aerodynamic coefficients); the blend airspeeds and numerics keep the defaults above.
AllocationConfig FromVehicle(const model::VehicleParams& params);

// Status bits of one allocation: controller::AllocationStatusBit in controller/status.h.

template <typename T>
struct AllocationInput {
  T thrust_N{0};                 ///< u1, force along -z_b the rotors are to produce [N]
  std::array<T, 3> moment_Nm{};  ///< Mx, My, Mz about the CG, FRD [N m]
  T collective_tilt_rad{0};      ///< a_c from the transition manager [rad]
  T airspeed_m_s{0};             ///< Va [m/s], >= 0
  /// Front rotors' force along +x_b [N], >= 0 (the transition manager's cruise propulsion
  /// command). Used only in the fixed-wing guard (cos(a_c) < front_cos_guard) and only when
  /// > 0: the two front rotors then give T_0 + T_1 = forward_thrust_N and the yaw the
  /// elevons leave, (h sin(a_c) + k cos(a_c)) (T_0 - T_1) (yaw before forward thrust when a
  /// rotor limit binds), the ailerons and the elevator taking back the pair's roll and pitch
  /// side effects; the rear rotor stays off. 0 keeps the guard's rotors at zero speed.
  T forward_thrust_N{0};
};

template <typename T>
struct AllocationOutput {
  std::array<T, 3> rotor_speed_rad_s{};  ///< w_0 (FL), w_1 (FR), w_2 (rear), in [0, w_max]
  /// Front tilts: a_c + delta, a_c - delta (kEqualTilts), or realigned from them with the
  /// same V_i and D (kAlongCollective; file comment), each in [tilt_min, tilt_max].
  std::array<T, 2> tilt_rad{};
  /// The solve's differential delta [rad] within its window (the equal-offset tilts
  /// a_c +- delta give the same thrust and moments as tilt_rad).
  T delta_rad{0};
  std::array<T, 2> elevon_rad{};         ///< e_L, e_R, in [-elevon_max, elevon_max]
  /// Thrust along -z_b [N], Mx, My, Mz [N m] produced by the outputs above (the forward
  /// map CalcProducedWrench of this allocator, at the input's airspeed).
  std::array<T, 4> achieved{};
  std::array<T, 4> shortfall{};  ///< demand - achieved (demand after kInputInvalid)
  std::uint32_t status{kAllocationOk};
};

template <typename T>
class ControlAllocator {
 public:
  /// @pre CheckAllocationConfig(config).ok() (host side).
  explicit ControlAllocator(const AllocationConfig& config);

  /// The allocation of one demand (see the file comment). Noexcept, no heap, never NaN.
  AllocationOutput<T> Allocate(const AllocationInput<T>& in) const noexcept;

  /// The forward map: thrust along -z_b [N] and Mx, My, Mz [N m] that the outputs produce
  /// at airspeed Va (rotors: T_i = kf w_i^2 at tilts a_0, a_1; elevons at q = rho Va^2 / 2).
  /// The same model Allocate inverts; `achieved` is this map of Allocate's outputs.
  std::array<T, 4> CalcProducedWrench(const AllocationOutput<T>& out,
                                      const T& airspeed_m_s) const noexcept;

  /// The rotors' share alone (elevons ignored), same conventions.
  std::array<T, 4> CalcRotorWrench(const std::array<T, 3>& thrust_N, const T& tilt0_rad,
                                   const T& tilt1_rad) const noexcept;

  const T& rotor_max_speed_rad_s() const { return w_max_; }

 private:
  struct Rotors {
    std::array<T, 3> thrust_N{};  ///< T_0, T_1, T_2
    T delta{0};                   ///< differential tilt [rad]
    T residual{0};                ///< |front residual|_1 after the iterations [N]
  };
  using Mat4 = std::array<std::array<T, 4>, 4>;

  /// Exact solve of the rotor map for demand v = (thrust, Mx, My, Mz) at a_c: T_2 and
  /// (V_0, V_1, D) from A^-1, then newton_iterations on the front pair from `start` (or,
  /// when cold, from the linearised solution). Unconstrained (limits are not applied).
  Rotors Solve(const std::array<T, 4>& v, const T& cos_ac, const T& sin_ac, const Rotors& start,
               bool cold) const noexcept;
  /// d(T_0, T_1, T_2, delta) / d(thrust, Mx, My, Mz) at x (rows: unknowns).
  Mat4 Sensitivity(const Rotors& x, const T& cos_ac, const T& sin_ac) const noexcept;
  /// Solve without a previous solution: the roots of the front system in [d_lo, d_hi]
  /// bracketed, refined and polished by Newton; the converged one with the least limit
  /// violation (see the .cc).
  Rotors ColdSolve(const std::array<T, 4>& v, const T& cos_ac, const T& sin_ac, const T& d_lo,
                   const T& d_hi) const noexcept;
  bool WithinLimits(const Rotors& x, const T& d_lo, const T& d_hi) const noexcept;
  /// Sum of the limit excesses [N] (delta's weighted by rotor_max_thrust / tilt_diff_max).
  T Violation(const Rotors& x, const T& d_lo, const T& d_hi) const noexcept;
  /// Yaw abandoned: delta frozen, the exactly linear (thrust, Mx, My) problem with the
  /// roll/pitch share scaled as needed and the thrust closest to the demand.
  /// The front pair's redundant degree of freedom set by front_pair (file comment): the
  /// clamped thrusts and tilts in, the same V_i and D out with Q_0 + Q_1 = 0 as far as the
  /// servo range and T_max allow; false when a force across the collective is left.
  bool AlignFrontPair(const T& ca, const T& sa, std::array<T, 3>* thrust,
                      std::array<T, 2>* tilt) const noexcept;
  Rotors FrozenDeltaSolve(const std::array<T, 4>& demand, const std::array<T, 3>& surface,
                          const T& ac, const T& delta) const noexcept;

  T h_, l2_, k_, cg_, ax_, ly_, lz_;
  Mat4 ainv_;  ///< rows V_0, V_1, T_2, D; columns thrust, Mx, My, Mz
  T t_max_, kf_, inv_kf_, w_max_;
  T tilt_min_, tilt_max_, diff_max_, e_max_;
  T half_rho_, roll_auth_, pitch_auth_, yaw_auth_;  ///< S b cl_da, S c cm_de, S b cn_da
  T v_blend_, inv_blend_span_, cos_guard_, yaw_thrust_band_;
  T slack_t_, slack_angle_, tol_t_, tol_angle_, tol_shortfall_, det_min_, tiny_;
  T converged_residual_, angle_weight_, lp_slack_t_, lp_slack_angle_, rp_backoff_;
  T cap_thrust_, cap_moment_, cap_airspeed_, finite_limit_, newton_delta_cap_, auth_min_;
  T half_pi_margin_;  ///< pi/2 - 1e-3: a tilt bound beyond it bounds H by T_max only
  int newton_iterations_, passes_;
  bool along_collective_, thrust_may_rise_;
};

}  // namespace tricert::controller
