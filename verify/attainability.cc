#include "verify/attainability.h"

// The only translation unit with CGAL (doc 07): the target that compiles it links
// CGAL::CGAL, which adds -frounding-math, to this file alone.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include "common/config_reader.h"
#include "common/errors.h"

namespace tricert::verify {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using Mesh = CGAL::Surface_mesh<Point3>;
using Vec3 = std::array<double, 3>;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// The allocator's airspeed cap (controller/allocation.cc, cap_airspeed_) [m/s].
constexpr double kMaxAirspeed = 340.0;
constexpr int kMaxDeltaSamples = 10000;

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Scale(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }
Vec3 Unit(const Vec3& a) { return Scale(1.0 / Norm(a), a); }
Vec3 ToVec(const Point3& p) { return {p.x(), p.y(), p.z()}; }

[[noreturn]] void Refuse(const std::string& field, double value, const std::string& expected) {
  throw std::invalid_argument("AttainableMomentSet: " + field + " = " + FormatNumber(value) +
                              ": expected " + expected);
}

/// A unit vector orthogonal to unit u, and the third of the right-handed basis.
std::pair<Vec3, Vec3> CompleteBasis(const Vec3& u) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(u[i]) < std::abs(u[k])) k = i;
  }
  Vec3 e{0.0, 0.0, 0.0};
  e[k] = 1.0;
  const Vec3 v = Unit(Cross(u, e));
  return {v, Cross(u, v)};
}

}  // namespace

struct AttainableMomentSet::Impl {
  OperatingPoint op;
  std::pair<double, double> window{0.0, 0.0};
  std::vector<double> deltas;
  std::size_t point_count{0};
  int dimension{-1};
  double volume{0.0};
  double flat_tol{0.0};
  std::vector<Facet> facets;
  std::vector<Vec3> hull_vertices;  ///< the 3D hull's vertices, sorted
  std::vector<Vec3> flat_vertices;  ///< extreme points of a flat set

  /// Adds the half-space n . m <= max over `vertices` of n . v: the offset is taken over
  /// every vertex, so that the facets contain the whole vertex set whatever the rounding of
  /// a normal.
  void AddFacet(const Vec3& normal, const std::vector<Vec3>& vertices) {
    double offset = -kInf;
    for (const Vec3& v : vertices) offset = std::max(offset, Dot(normal, v));
    facets.push_back({normal, offset});
  }
  void BuildHull3(const std::vector<Vec3>& points);
  void BuildFlat(const std::vector<Vec3>& points, int dim, const Vec3& a, const Vec3& b,
                 const Vec3& c);
};

void AttainableMomentSet::Impl::BuildHull3(const std::vector<Vec3>& points) {
  std::vector<Point3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p[0], p[1], p[2]);
  Mesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);

  // The result must not depend on how CGAL triangulated the hull: its quickhull keys a
  // std::map by vertex handle (an address), so faces with more than three coplanar vertices
  // come out triangulated differently from run to run. So the vertices are sorted, and each
  // facet is derived from its set of vertices alone.
  std::vector<Vec3> verts;
  verts.reserve(hull.number_of_vertices());
  for (const auto v : hull.vertices()) verts.push_back(ToVec(hull.point(v)));
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  Vec3 centroid{0.0, 0.0, 0.0};
  for (const Vec3& v : verts) centroid = Add(centroid, v);
  centroid = Scale(1.0 / static_cast<double>(verts.size()), centroid);

  // Each triangle's plane gives the set of hull vertices within flat_tol of it: for the
  // triangles of one facet, the facet's vertex set. A triangle whose vertices are nearly
  // collinear (a needle, its computed normal meaningless) gives a set without three points
  // spanning more than flat_tol: not a facet, skipped (its true facet has other triangles).
  std::vector<std::vector<std::size_t>> sets;
  for (const auto f : hull.faces()) {
    std::array<Vec3, 3> t{};
    int j = 0;
    for (const auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (j < 3) t[j] = ToVec(hull.point(v));
      ++j;
    }
    const Vec3 n = Cross(Sub(t[1], t[0]), Sub(t[2], t[0]));
    if (!(Norm(n) > 0.0)) continue;
    const Vec3 u = Unit(n);
    std::vector<std::size_t> on;
    for (std::size_t i = 0; i < verts.size(); ++i) {
      if (std::abs(Dot(u, Sub(verts[i], t[0]))) <= flat_tol) on.push_back(i);
    }
    if (on.size() >= 3) sets.push_back(std::move(on));
  }
  std::sort(sets.begin(), sets.end());
  sets.erase(std::unique(sets.begin(), sets.end()), sets.end());

  for (const std::vector<std::size_t>& on : sets) {
    // The plane of the set's best-spread triple: p its first vertex, q the farthest from p,
    // r the farthest from the line pq (first on ties: deterministic).
    const Vec3& p = verts[on.front()];
    std::size_t qi = on.front(), ri = on.front();
    double best = -1.0;
    for (const std::size_t i : on) {
      const double d = Norm(Sub(verts[i], p));
      if (d > best) best = d, qi = i;
    }
    const Vec3 pq = Unit(Sub(verts[qi], p));
    best = -1.0;
    for (const std::size_t i : on) {
      const double d = Norm(Cross(pq, Sub(verts[i], p)));
      if (d > best) best = d, ri = i;
    }
    if (!(best > flat_tol)) continue;  // a needle
    Vec3 n = Unit(Cross(pq, Sub(verts[ri], p)));
    if (Dot(n, Sub(p, centroid)) < 0.0) n = Scale(-1.0, n);
    AddFacet(n, verts);
    // Its area (CGAL's 2D hull of the vertex set in the plane, which drops any vertex inside
    // the facet or on an edge; shoelace formula) for the volume, a sum of pyramids from the
    // centroid: area x height / 3.
    const Vec3 v = Cross(n, pq);
    std::vector<Point2> in_plane, polygon;
    for (const std::size_t i : on) {
      const Vec3 d = Sub(verts[i], p);
      in_plane.emplace_back(Dot(d, pq), Dot(d, v));
    }
    CGAL::convex_hull_2(in_plane.begin(), in_plane.end(), std::back_inserter(polygon));
    double area = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point2& a = polygon[i];
      const Point2& b = polygon[(i + 1) % polygon.size()];
      area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    volume += std::abs(area) * (facets.back().offset - Dot(n, centroid)) / 3.0;
  }
  hull_vertices = std::move(verts);
}

void AttainableMomentSet::Impl::BuildFlat(const std::vector<Vec3>& points, int dim, const Vec3& a,
                                          const Vec3& b, const Vec3& c) {
  // An orthonormal basis (u, v, w) whose first `dim` vectors span the affine hull.
  Vec3 u{1.0, 0.0, 0.0}, v{0.0, 1.0, 0.0}, w{0.0, 0.0, 1.0};
  if (dim >= 1) {
    u = Unit(Sub(b, a));
    if (dim == 2) {
      w = Unit(Cross(u, Sub(c, a)));
      v = Cross(w, u);
    } else {
      std::tie(v, w) = CompleteBasis(u);
    }
  }
  if (dim == 2) {
    // The polygon: CGAL's 2D hull of the points in (u, v), counterclockwise; each edge
    // (dx, dy) has the outward normal (dy, -dx) in the plane.
    std::vector<Point2> projected, polygon;
    projected.reserve(points.size());
    for (const Vec3& p : points) {
      const Vec3 d = Sub(p, a);
      projected.emplace_back(Dot(d, u), Dot(d, v));
    }
    CGAL::convex_hull_2(projected.begin(), projected.end(), std::back_inserter(polygon));
    for (const Point2& q : polygon) {
      flat_vertices.push_back(Add(a, Add(Scale(q.x(), u), Scale(q.y(), v))));
    }
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point2& p0 = polygon[i];
      const Point2& p1 = polygon[(i + 1) % polygon.size()];
      const Vec3 n = Add(Scale(p1.y() - p0.y(), u), Scale(p0.x() - p1.x(), v));
      if (Norm(n) > 0.0) AddFacet(Unit(n), points);
    }
    AddFacet(w, points);
    AddFacet(Scale(-1.0, w), points);
    return;
  }
  // A segment or a point: the slabs of the basis (the caps along u are its ends).
  flat_vertices.push_back(a);
  if (dim == 1) flat_vertices.push_back(b);
  for (const Vec3& s : {u, v, w}) {
    AddFacet(s, points);
    AddFacet(Scale(-1.0, s), points);
  }
}

AttainableMomentSet::AttainableMomentSet(const model::VehicleParams& params,
                                         const OperatingPoint& op,
                                         const AttainabilityOptions& options)
    : AttainableMomentSet(controller::FromVehicle(params), op, options) {}

AttainableMomentSet::AttainableMomentSet(const controller::AllocationConfig& config,
                                         const OperatingPoint& op,
                                         const AttainabilityOptions& options)
    : impl_(std::make_unique<Impl>()) {
  // 1. Inputs.
  controller::ValidateOrThrow(config, "allocation");
  const double t_min = config.tilt_min_rad, t_max = config.tilt_max_rad;
  const double ac = op.collective_tilt_rad;
  if (!(ac >= t_min && ac <= t_max)) {
    Refuse("collective_tilt_rad", ac,
           "a number in [tilt_min_rad, tilt_max_rad] = [" + FormatNumber(t_min) + ", " +
               FormatNumber(t_max) + "]");
  }
  if (!std::isfinite(op.thrust_N)) Refuse("thrust_N", op.thrust_N, "a finite number");
  if (!(op.airspeed_m_s >= 0.0 && op.airspeed_m_s <= kMaxAirspeed)) {
    Refuse("airspeed_m_s", op.airspeed_m_s, "a number in [0, 340]");
  }
  if (!(options.delta_samples >= 2 && options.delta_samples <= kMaxDeltaSamples)) {
    Refuse("delta_samples", options.delta_samples, "an integer in [2, 10000]");
  }
  Impl& s = *impl_;
  s.op = op;
  // The window of controller/allocation.cc: |delta| <= tilt_diff_max, a_c +- delta in range.
  const double dmax = config.tilt_diff_max_rad;
  const double d_lo = std::max({-dmax, t_min - ac, ac - t_max});
  const double d_hi = std::min({dmax, t_max - ac, ac - t_min});
  s.window = {d_lo, d_hi};
  if (options.fixed_delta_rad) {
    const double d = *options.fixed_delta_rad;
    if (!(d >= d_lo && d <= d_hi)) {
      Refuse("fixed_delta_rad", d,
             "a number in the window [" + FormatNumber(d_lo) + ", " + FormatNumber(d_hi) +
                 "] (tilt_diff_max_rad and the tilt range at collective_tilt_rad " +
                 FormatNumber(ac) + ")");
    }
    s.deltas = {d};
  } else if (d_hi - d_lo > 0.0) {
    const int n = options.delta_samples;
    for (int k = 0; k < n; ++k) {
      s.deltas.push_back(k == n - 1 ? d_hi
                                    : d_lo + (d_hi - d_lo) * static_cast<double>(k) /
                                                 static_cast<double>(n - 1));
    }
  } else {
    s.deltas = {d_lo};  // a window of zero width: one (exact) slice
  }
  const double tmax = config.rotor_max_thrust_N;
  const double u1 = op.thrust_N;
  if (!options.fixed_delta_rad && options.thrust_constrained && d_hi - d_lo > 0.0) {
    // The breakpoints of the slice (thrust constrained): where the plane passes through a
    // cube vertex (b0, b1, b2) in {0, 1}^3, i.e. Tmax (b0 cos a0 + b1 cos a1 + b2 cos g3) = u1,
    // and where a front thrust line is horizontal (cos a_i = 0). There the slice's vertices
    // change edges: their paths in delta have a kink, which sampling on both sides would cut
    // by O(step) instead of the O(step^2) of a smooth path. Between breakpoints each vertex
    // lies on one edge and moves smoothly.
    const double cg = std::cos(config.rear_cant_rad), half_pi = 0.5 * std::numbers::pi;
    std::vector<double> candidates{half_pi - ac, -half_pi - ac, ac - half_pi, ac + half_pi};
    for (const double b2 : {0.0, 1.0}) {
      const double x = u1 / tmax - b2 * cg;
      if (std::abs(x) <= 1.0) {
        const double r = std::acos(x);
        // b0 = 1, b1 = 0: cos(a_c + delta) = x; b0 = 0, b1 = 1: cos(a_c - delta) = x.
        for (const double d : {r - ac, -r - ac, ac - r, ac + r}) candidates.push_back(d);
      }
      // b0 = b1 = 1: cos(a_c + delta) + cos(a_c - delta) = 2 cos(a_c) cos(delta) = x.
      const double ca = std::cos(ac);
      if (ca != 0.0 && std::abs(x / (2.0 * ca)) <= 1.0) {
        const double r = std::acos(x / (2.0 * ca));
        candidates.push_back(r);
        candidates.push_back(-r);
      }
    }
    for (const double d : candidates) {
      if (d > d_lo && d < d_hi) s.deltas.push_back(d);
    }
    std::sort(s.deltas.begin(), s.deltas.end());
    s.deltas.erase(std::unique(s.deltas.begin(), s.deltas.end()), s.deltas.end());
  }

  // 2. The rotor points, through the allocator's forward map.
  const controller::ControlAllocator<double> allocator(config);
  // A cube vertex within rounding of the plane is on it (the thrust is a sum of three
  // products of magnitude <= Tmax).
  const double thrust_tol = 64.0 * kEps * 3.0 * tmax;
  std::vector<Vec3> rotor;
  for (const double delta : s.deltas) {
    const double a0 = ac + delta, a1 = ac - delta;
    const auto map = [&](const std::array<double, 3>& t) {
      return allocator.CalcRotorWrench(t, a0, a1);
    };
    std::array<std::array<double, 3>, 8> corner{};
    std::array<std::array<double, 4>, 8> wrench{};
    for (int m = 0; m < 8; ++m) {
      for (int i = 0; i < 3; ++i) corner[m][i] = (m >> i & 1) ? tmax : 0.0;
      wrench[m] = map(corner[m]);
    }
    if (!options.thrust_constrained) {
      for (const auto& w : wrench) rotor.push_back({w[1], w[2], w[3]});
      continue;
    }
    // Residual u1 - thrust at each corner: on the plane within rounding, or on one side.
    std::array<double, 8> res{};
    for (int m = 0; m < 8; ++m) {
      res[m] = u1 - wrench[m][0];
      if (std::abs(res[m]) <= thrust_tol) rotor.push_back({wrench[m][1], wrench[m][2], wrench[m][3]});
    }
    // Each edge whose ends lie strictly on opposite sides crosses the plane once; the
    // thrust is linear along it, so the crossing is where the residual interpolates to 0.
    for (int m = 0; m < 8; ++m) {
      for (int i = 0; i < 3; ++i) {
        if (m >> i & 1) continue;
        const int n = m | (1 << i);
        if (std::abs(res[m]) <= thrust_tol || std::abs(res[n]) <= thrust_tol) continue;
        if ((res[m] > 0.0) == (res[n] > 0.0)) continue;
        std::array<double, 3> t = corner[m];
        t[i] = std::clamp(tmax * res[m] / (res[m] - res[n]), 0.0, tmax);
        const auto w = map(t);
        rotor.push_back({w[1], w[2], w[3]});
      }
    }
  }

  // 3. The elevons: the corners of their square of deflections at q, added as a Minkowski
  // sum (their moments do not depend on the rotors, and they produce no thrust).
  std::vector<Vec3> points;
  if (op.airspeed_m_s > 0.0 && !rotor.empty()) {
    std::vector<Vec3> surface;
    const double e = config.elevon_max_rad;
    for (const double el : {-e, e}) {
      for (const double er : {-e, e}) {
        controller::AllocationOutput<double> out;
        out.elevon_rad = {el, er};
        const auto w = allocator.CalcProducedWrench(out, op.airspeed_m_s);
        surface.push_back({w[1], w[2], w[3]});
      }
    }
    for (const Vec3& r : rotor) {
      for (const Vec3& f : surface) points.push_back(Add(r, f));
    }
  } else {
    points = std::move(rotor);
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  s.point_count = points.size();

  // 4. Affine dimension within flat_tol, then the hull.
  const double lever =
      config.front_rotor_spacing_m + config.front_rotor_offset_m + config.rear_rotor_offset_m;
  double extent = 0.0;
  if (!points.empty()) {
    Vec3 lo = points.front(), hi = points.front();
    for (const Vec3& p : points) {
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], p[i]);
        hi[i] = std::max(hi[i], p[i]);
      }
    }
    extent = Norm(Sub(hi, lo));
  }
  s.flat_tol = 1024.0 * kEps * std::max(extent, 3.0 * tmax * lever);
  if (points.empty()) return;  // the thrust is not attainable anywhere in the window

  const auto farthest = [&](auto&& distance) {
    std::size_t best = 0;
    double best_d = -1.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double d = distance(points[i]);
      if (d > best_d) {
        best_d = d;
        best = i;
      }
    }
    return std::pair{points[best], best_d};
  };
  const Vec3 a = farthest([&](const Vec3& p) { return Norm(Sub(p, points.front())); }).first;
  const auto [b, ab] = farthest([&](const Vec3& p) { return Norm(Sub(p, a)); });
  int dim = 0;
  Vec3 c = a;
  if (ab > s.flat_tol) {
    dim = 1;
    const Vec3 u = Unit(Sub(b, a));
    const auto [cc, dist_line] =
        farthest([&](const Vec3& p) { return Norm(Cross(u, Sub(p, a))); });
    c = cc;
    if (dist_line > s.flat_tol) {
      dim = 2;
      const Vec3 n = Unit(Cross(u, Sub(c, a)));
      const double thickness =
          farthest([&](const Vec3& p) { return std::abs(Dot(n, Sub(p, a))); }).second;
      if (thickness > s.flat_tol) dim = 3;
    }
  }
  s.dimension = dim;
  if (dim == 3) {
    s.BuildHull3(points);
  } else {
    s.BuildFlat(points, dim, a, b, c);
  }
}

AttainableMomentSet::~AttainableMomentSet() = default;
AttainableMomentSet::AttainableMomentSet(AttainableMomentSet&&) noexcept = default;
AttainableMomentSet& AttainableMomentSet::operator=(AttainableMomentSet&&) noexcept = default;

double AttainableMomentSet::SignedDistance(const std::array<double, 3>& m) const {
  if (!(std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]))) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double margin = kInf;
  for (const Facet& f : impl_->facets) margin = std::min(margin, f.offset - Dot(f.normal, m));
  return impl_->facets.empty() ? -kInf : margin;
}

bool AttainableMomentSet::Contains(const std::array<double, 3>& m, double tolerance_Nm) const {
  return SignedDistance(m) >= -tolerance_Nm;
}

std::size_t AttainableMomentSet::FacetCount() const { return impl_->facets.size(); }
const std::vector<Facet>& AttainableMomentSet::Facets() const { return impl_->facets; }
double AttainableMomentSet::Volume() const { return impl_->volume; }
int AttainableMomentSet::Dimension() const { return impl_->dimension; }
std::size_t AttainableMomentSet::PointCount() const { return impl_->point_count; }
const OperatingPoint& AttainableMomentSet::operating_point() const { return impl_->op; }
std::pair<double, double> AttainableMomentSet::delta_window() const { return impl_->window; }
const std::vector<double>& AttainableMomentSet::deltas() const { return impl_->deltas; }
double AttainableMomentSet::flat_tolerance_Nm() const { return impl_->flat_tol; }

std::vector<std::array<double, 3>> AttainableMomentSet::Vertices() const {
  return impl_->dimension < 3 ? impl_->flat_vertices : impl_->hull_vertices;
}

TrajectoryAttainability CheckTrajectoryAttainability(const controller::AllocationConfig& config,
                                                     const std::vector<AttainabilityQuery>& samples,
                                                     const TrajectoryCheckOptions& options) {
  const auto refuse = [](const std::string& what) {
    throw std::invalid_argument("CheckTrajectoryAttainability: " + what);
  };
  if (samples.empty()) refuse("expected at least one sample, got 0");
  for (const auto& [name, v] : {std::pair{"tilt_tolerance_rad", options.tilt_tolerance_rad},
                                std::pair{"thrust_tolerance_N", options.thrust_tolerance_N},
                                std::pair{"airspeed_tolerance_m_s", options.airspeed_tolerance_m_s}}) {
    if (!(v >= 0.0 && v < kInf)) refuse(std::string(name) + " = " + FormatNumber(v) + ": expected a number >= 0");
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = samples[k].t_s;
    if (!std::isfinite(t) || (k > 0 && !(t > samples[k - 1].t_s))) {
      refuse("expected finite, strictly increasing times, got t[" + std::to_string(k) + "] = " +
             FormatNumber(t) + (k > 0 ? " after " + FormatNumber(samples[k - 1].t_s) : ""));
    }
  }

  TrajectoryAttainability r;
  r.samples.reserve(samples.size());
  r.worst_margin_Nm = kInf;
  std::optional<AttainableMomentSet> set;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const AttainabilityQuery& q = samples[k];
    AttainabilitySample out{q.t_s, 0.0, false, false};
    const bool reuse =
        set && std::abs(q.collective_tilt_rad - set->operating_point().collective_tilt_rad) <=
                   options.tilt_tolerance_rad &&
        std::abs(q.thrust_N - set->operating_point().thrust_N) <= options.thrust_tolerance_N &&
        std::abs(q.airspeed_m_s - set->operating_point().airspeed_m_s) <=
            options.airspeed_tolerance_m_s;
    if (!reuse) {
      try {
        set.emplace(config, OperatingPoint{q.collective_tilt_rad, q.thrust_N, q.airspeed_m_s},
                    options.set);
      } catch (const std::invalid_argument& e) {
        refuse("sample " + std::to_string(k) + " (t = " + FormatNumber(q.t_s) + " s): " + e.what());
      }
      out.set_built = true;
      ++r.sets_built;
    }
    out.set_empty = set->IsEmpty();
    out.margin_Nm = set->SignedDistance(q.moment_Nm);
    if (std::isnan(out.margin_Nm)) out.margin_Nm = -kInf;  // a non-finite command is not attainable
    const double duration = k + 1 < samples.size() ? samples[k + 1].t_s - q.t_s
                            : k > 0               ? q.t_s - samples[k - 1].t_s
                                                  : 0.0;
    if (out.margin_Nm < 0.0) {
      r.time_outside_s += duration;
      ++r.samples_outside;
      if (!r.first_outside_s) r.first_outside_s = q.t_s;
      if (out.set_empty) r.time_empty_s += duration;
    }
    if (out.margin_Nm < r.worst_margin_Nm) {
      r.worst_margin_Nm = out.margin_Nm;
      r.worst_margin_t_s = q.t_s;
    }
    r.samples.push_back(out);
  }
  return r;
}

}  // namespace tricert::verify
