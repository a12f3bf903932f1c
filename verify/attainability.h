#pragma once
/// @file
/// Attainable moment set of the full vehicle (doc 02 s4; issue 4 item 4): the body moments
/// (Mx, My, Mz) the actuators can produce at a given collective front tilt a_c, total thrust
/// u1 along -z_b and airspeed Va, as a convex polytope (Durham, "Constrained control
/// allocation", J. Guidance 16(4), 1993: the attainable moment subset), and the check of a
/// commanded-moment trajectory against it. Host code; CGAL is used in attainability.cc only
/// (no CGAL type here: doc 07, one CGAL translation unit costs ~20 s and ~1 GB to compile).
///
/// The actuators and their limits are those of controller/allocation.h: rotor thrusts T_i in
/// [0, Tmax] (Tmax = rotor_max_thrust_N = kf w_max^2), differential tilt delta in
/// [-tilt_diff_max, +tilt_diff_max] with both front tilts a_c +- delta inside
/// [tilt_min, tilt_max], elevons e_L, e_R in [-elevon_max, +elevon_max] whose moments scale
/// with q = rho Va^2 / 2; and the thrust constraint: the rotors' thrust along -z_b equals u1.
/// Every sample is mapped by the allocator's own forward map
/// (ControlAllocator<double>::CalcRotorWrench and CalcProducedWrench), so that there is one
/// definition of the actuator-to-wrench map.
///
/// Construction (see the .cc): for a fixed delta the rotor map T -> (thrust, Mx, My, Mz) is
/// linear, so the slice thrust = u1 of the thrust cube [0, Tmax]^3 is a convex polygon whose
/// vertices are the cube's vertices on the plane and the plane's intersections with the
/// cube's edges; these are computed in closed form and mapped (at most 6 per delta). delta
/// is sampled at `delta_samples` evenly spaced values across its window, ends included, plus
/// the slice's breakpoints in the window (where the plane passes through a cube vertex or a
/// front thrust line is horizontal: there the slice's vertices change edges, and their paths
/// in delta have a kink that sampling across would cut by O(step), not O(step^2)). The
/// elevons' moments form the parallelogram image of their square of deflections (they
/// produce no thrust in this map), added as a Minkowski sum: the hull of the pairwise sums.
/// The convex hull of all points is built by CGAL::convex_hull_3 (exact predicates, inexact
/// constructions); each facet is then derived from its set of hull vertices (so coplanar
/// triangles become one facet, and the result does not depend on CGAL's triangulation of
/// them, which varies from run to run), kept as a unit outward normal n and an offset d
/// (n . m <= d inside), in double; the volume is the sum of the pyramids on the facets.
/// Measured sampling error with the default 17 samples (tests/verify/attainability_test.cc):
/// moments the allocator attains lie at most 0.025 N m outside the hull.
///
/// WHAT THE SET IS (read before using a margin as a proof):
///  - For a fixed delta (`fixed_delta_rad`, or a window of zero width) the set is exact: a
///    polygon (thrust constrained; flat, volume 0) or a parallelepiped (thrust free), plus
///    the elevons' parallelogram. Up to rounding of the double arithmetic.
///  - Over a delta window the true set is the union over delta of those convex sets: not
///    convex in general (the tilt enters through cos and sin). The hull of the sampled
///    deltas is an INNER approximation of the convex hull of the true set (every sample is
///    attainable), and that convex hull is an OUTER approximation of the true set. So a
///    moment outside the hull may still be attainable between two samples (by less than
///    the sampling error, which falls with the square of the sample spacing), and a moment
///    inside may not be attainable at all (in a non-convex dent between the delta slices).
///  - It is the physical set: the allocation (controller/allocation.h) does not reach all of
///    it, e.g. below its blend airspeed it does not use the elevons at all, and its stated
///    priorities may give up a moment for the thrust.
///
/// THE MARGIN (SignedDistance) is the Euclidean signed distance to the set: inside, the
/// distance to its boundary (the least facet slack); outside, minus the distance to the set
/// (computed on the facets the moment sees: the nearest point lies on one of them); for a
/// flat set, minus the distance to it (0 on it). It is 1-Lipschitz in the set: for any two
/// compact convex sets K, K', |s(m, K) - s(m, K')| <= d_H(K, K') (s(m, K) = min over unit u
/// of h_K(u) - u . m, h the support function), which is what lets a set built at one sample
/// stand for the next ones (HausdorffBound, CheckTrajectoryAttainability).
///
/// Degenerate sets are results, not errors: a thrust outside what the rotors can produce in
/// the whole window gives the EMPTY set (no point; every margin -infinity); a flat set
/// (affine dimension < 3 within 1024 epsilon of its size: a fixed-delta slice, or all
/// rotors saturated) gives volume 0 and facets that bound it in its affine hull (the
/// in-plane edges and the two sides of the plane), so that its margin is at most about 0
/// everywhere and about 0 on the set. Bad numbers are errors: std::invalid_argument
/// naming the field, its value and the accepted range; an invalid AllocationConfig
/// throws tricert::ConfigError with CheckAllocationConfig's field and range.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "controller/allocation.h"
#include "model/vehicle_params.h"

namespace tricert::verify {

/// Where the set is built: the allocator's inputs other than the moments.
struct OperatingPoint {
  double collective_tilt_rad{0.0};  ///< a_c [rad], in [tilt_min, tilt_max]
  double thrust_N{0.0};             ///< u1 along -z_b [N], finite (any value: see IsEmpty)
  double airspeed_m_s{0.0};         ///< Va [m/s], in [0, 340] (the allocator's cap)
};

/// How the set is built.
struct AttainabilityOptions {
  /// delta values sampled evenly across the window, ends included (the breakpoints are
  /// added to them); in [2, 10000]. Default 17 (step 3.75 deg with the 30 deg
  /// tilt_diff_max of model::VehicleParams).
  int delta_samples{17};
  /// true (the flight case): the rotors' thrust equals u1. false: T anywhere in the cube,
  /// thrust free, u1 ignored (with a fixed delta and Va = 0 the set is the parallelepiped
  /// image of the cube, the known-answer case).
  bool thrust_constrained{true};
  /// When set, delta is this value [rad] instead of sampled (must lie in the window).
  std::optional<double> fixed_delta_rad;
};

/// One facet: n . m <= offset for every m of the set; n unit, outward.
struct Facet {
  std::array<double, 3> normal{};
  double offset{0.0};
};

/// The attainable moment set at one operating point (see the file comment).
class AttainableMomentSet {
 public:
  /// Builds the set. Throws tricert::ConfigError when CheckAllocationConfig(config) fails,
  /// std::invalid_argument for an operating point or option out of range.
  AttainableMomentSet(const controller::AllocationConfig& config, const OperatingPoint& op,
                      const AttainabilityOptions& options = {});
  /// The same with controller::FromVehicle(params), the configuration the plant flies with.
  AttainableMomentSet(const model::VehicleParams& params, const OperatingPoint& op,
                      const AttainabilityOptions& options = {});
  ~AttainableMomentSet();
  AttainableMomentSet(AttainableMomentSet&&) noexcept;
  AttainableMomentSet& operator=(AttainableMomentSet&&) noexcept;
  AttainableMomentSet(const AttainableMomentSet&) = delete;
  AttainableMomentSet& operator=(const AttainableMomentSet&) = delete;

  /// Signed margin of a moment [N m] (see THE MARGIN above): >= 0 inside, the distance to
  /// the boundary; < 0 outside, minus the distance to the set. -infinity when the set is
  /// empty; NaN for a non-finite m.
  double SignedDistance(const std::array<double, 3>& moment_Nm) const;
  /// An upper bound on the Hausdorff distance [N m] between this set and the one built with
  /// the same configuration and options at `op` (so the margin of any moment at `op` lies
  /// within +- this of SignedDistance): 0 at this set's own operating point; +infinity when
  /// the two sets are not built from the same delta slices (a breakpoint entered or left the
  /// window, a slice emptied or filled) or `op` is out of range. Computed without a hull:
  /// the slices' points at `op` against this set's, slice by slice (d_H of two hulls is at
  /// most that of their generating point sets), plus the elevons' parallelogram, plus a
  /// rounding allowance of 4 flat_tolerance_Nm().
  double HausdorffBound(const OperatingPoint& op) const;
  /// Bounds [lo, hi] on the margin of `moment_Nm` against the set at `op` (same
  /// configuration and options), from this set's facets and the points at `op`, without a
  /// hull: local to the moment (the facets near it), so much tighter than
  /// SignedDistance +- HausdorffBound where the set moves unevenly (a tilt change moves the
  /// front rotors' slice vertices far more than the rest). Nothing for a set that is not 3D,
  /// an empty set at `op`, an `op` out of range or a non-finite moment.
  std::optional<std::pair<double, double>> MarginInterval(const std::array<double, 3>& moment_Nm,
                                                          const OperatingPoint& op) const;
  /// The set at `op` (same configuration and options) from this set's facet structure: the
  /// same hull vertices (by name: their delta slice, cube corner or edge, elevon corner) at
  /// their positions at `op`, with the same facets, kept only if that is still the convex
  /// hull of the points at `op`: each facet's vertices coplanar and in convex order, and
  /// every point at `op` inside every facet's plane (within flat_tolerance_Nm). Then the
  /// result is the set the constructor builds at `op` (its facets, margins and volume, to
  /// rounding), in tens of microseconds instead of a CGAL hull's milliseconds. Nothing when
  /// the structure changed (a vertex appeared or vanished), the set is not 3D or `op` is out
  /// of range: build it then.
  std::optional<AttainableMomentSet> Transport(const OperatingPoint& op) const;
  /// SignedDistance(m) >= -tolerance (false for NaN and for the empty set).
  bool Contains(const std::array<double, 3>& moment_Nm, double tolerance_Nm = 0.0) const;

  /// Facets after merging coplanar triangles (a parallelepiped has 6); 0 when empty.
  std::size_t FacetCount() const;
  const std::vector<Facet>& Facets() const;
  /// Volume [(N m)^3]; 0 for a flat or empty set.
  double Volume() const;
  /// Affine dimension of the point set: 3, 2, 1, 0, or -1 when empty.
  int Dimension() const;
  bool IsEmpty() const { return Dimension() < 0; }
  /// The hull's vertices (3D), or the extreme points of a flat set.
  std::vector<std::array<double, 3>> Vertices() const;
  /// Points the hull was built from (rotor slice vertices x elevon corners).
  std::size_t PointCount() const;

  const OperatingPoint& operating_point() const;
  /// The delta window [lo, hi] at this a_c, and the deltas sampled in it (sorted, with the
  /// breakpoints).
  std::pair<double, double> delta_window() const;
  const std::vector<double>& deltas() const;
  /// The tolerance [N m] below which the set counts as flat and coplanar triangles merge:
  /// 1024 epsilon x max(the points' extent, 3 Tmax (L1 + L2 + L3)).
  double flat_tolerance_Nm() const;

 private:
  struct Impl;
  explicit AttainableMomentSet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// ---- Along a trajectory ----

/// One sample of a trajectory: what sim/simulate.h's Sample carries (t, u1_N,
/// moment_Nm, collective_tilt_rad, airspeed_m_s), without depending on it.
struct AttainabilityQuery {
  double t_s{0.0};
  double collective_tilt_rad{0.0};
  double thrust_N{0.0};
  double airspeed_m_s{0.0};
  std::array<double, 3> moment_Nm{};  ///< the commanded moment
};

struct TrajectoryCheckOptions {
  AttainabilityOptions set{};
  /// A set made for an earlier sample serves a later one while it bounds that sample's
  /// margin (HausdorffBound, else the tighter MarginInterval) to within reuse_fraction x
  /// |margin|: the sign of the margin is then certain and its value known to within that
  /// fraction. Otherwise the sample gets a set of its own (transported from a nearby one,
  /// else built). In [0, 1): 0 makes a set at every change of the operating point.
  double reuse_fraction{0.25};
  /// The reported worst margin is one computed on its sample's own set, and no sample's
  /// margin can be lower than it by more than this [N m] (samples whose interval reaches
  /// below get sets of their own until none does). >= 0, finite. Default 0.025 N m: the
  /// 17-sample set's own error against the true attainable set (the file comment), below
  /// which a finer worst margin says nothing more about the vehicle.
  double worst_margin_resolution_Nm{0.025};
  /// false: every set a sample needs is built by CGAL, none transported from a neighbour
  /// (the reference the transported sets are tested and benchmarked against).
  bool transport{true};
};

/// Per sample: its margin (SignedDistance of the commanded moment; -infinity when the set
/// was empty, i.e. the thrust itself was not attainable, or the moment not finite), how far
/// the margin of the sample's own set can be from it, and whether a set was built for it.
struct AttainabilitySample {
  double t_s{0.0};
  double margin_Nm{0.0};
  /// The margin at the sample's own operating point lies in margin_Nm +- this [N m] (0 when
  /// the set was made at the sample or at the same operating point; else the half-width of
  /// the reused set's bound, margin_Nm its centre); at most reuse_fraction x |margin_Nm|, so
  /// the sign is that of the sample's own set.
  double margin_bound_Nm{0.0};
  bool set_built{false};
  bool set_empty{false};
};

/// Sample k stands for [t_k, t_{k+1}); the last one for as long as the one before it (a
/// uniform grid's step; 0 when there is a single sample).
struct TrajectoryAttainability {
  std::vector<AttainabilitySample> samples;
  double time_outside_s{0.0};  ///< sum of the durations of the samples with margin < 0
  std::size_t samples_outside{0};
  double worst_margin_Nm{0.0};  ///< the smallest margin (-infinity if a set was empty)
  double worst_margin_t_s{0.0};  ///< its time (the first, on a tie)
  std::optional<double> first_outside_s;  ///< first t with margin < 0
  double time_empty_s{0.0};  ///< part of time_outside_s where the thrust was unattainable
  std::size_t sets_built{0};  ///< sets made (built by CGAL or transported)
  std::size_t sets_transported{0};  ///< of sets_built, those made by Transport (no CGAL hull)
  std::size_t samples_bounded{0};  ///< samples whose margin_bound_Nm > 0
};

/// Checks each commanded moment against the attainable set of its sample's a_c, u1 and Va,
/// building a set only where a reused one cannot decide (TrajectoryCheckOptions). The
/// inside/outside classification of every sample, time_outside_s, samples_outside and
/// first_outside_s are those of each sample's own set; worst_margin_Nm is a margin of its
/// sample's own set, within worst_margin_resolution_Nm of the least. Throws
/// std::invalid_argument for no sample, a time that is not finite or not strictly
/// increasing, an option out of range, or a sample whose operating point the set refuses
/// (the message names the sample index and time); ConfigError for an invalid config.
TrajectoryAttainability CheckTrajectoryAttainability(const controller::AllocationConfig& config,
                                                     const std::vector<AttainabilityQuery>& samples,
                                                     const TrajectoryCheckOptions& options = {});

}  // namespace tricert::verify
