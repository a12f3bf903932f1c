#include "verify/attainability.h"

// The only translation unit with CGAL (doc 07): the target that compiles it links
// CGAL::CGAL, which adds -frounding-math, to this file alone.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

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

/// Distance from m to the segment [a, b].
double SegmentDistance(const Vec3& m, const Vec3& a, const Vec3& b) {
  const Vec3 ab = Sub(b, a);
  const double len2 = Dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(Dot(Sub(m, a), ab) / len2, 0.0, 1.0) : 0.0;
  return Norm(Sub(m, Add(a, Scale(t, ab))));
}

/// Distance from m to a convex polygon in space: its vertices in counterclockwise order
/// seen from the side its unit normal n points to. The foot of m on the plane is inside
/// when it is on the left of every edge; otherwise the nearest point is on an edge.
double PolygonDistance(const Vec3& m, const std::vector<Vec3>& poly, const Vec3& n) {
  if (poly.size() == 1) return Norm(Sub(m, poly[0]));
  if (poly.size() >= 3) {
    const double h = Dot(n, Sub(m, poly[0]));
    const Vec3 foot = Sub(m, Scale(h, n));
    bool inside = true;
    for (std::size_t i = 0; i < poly.size() && inside; ++i) {
      const Vec3& a = poly[i];
      const Vec3& b = poly[(i + 1) % poly.size()];
      inside = Dot(n, Cross(Sub(b, a), Sub(foot, a))) >= 0.0;
    }
    if (inside) return std::abs(h);
  }
  double best = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, SegmentDistance(m, poly[i], poly[(i + 1) % poly.size()]));
  }
  return best;
}

/// The squared Hausdorff distance of two finite point sets, or `floor2` if it is smaller
/// (the inner searches stop at a partner within floor2: used to take a maximum over
/// several pairs of sets). Each point is tried first against the one of the same index:
/// the generation order is the same at nearby operating points.
template <std::size_t N>
double HausdorffSquared(const std::array<Vec3, N>& a, int na, const std::array<Vec3, N>& b, int nb,
                        double floor2) {
  double h2 = floor2;
  const auto directed = [&h2](const std::array<Vec3, N>& p, int np, const std::array<Vec3, N>& q, int nq) {
    for (int i = 0; i < np; ++i) {
      const auto d2 = [&](int j) {
        const Vec3 d = Sub(p[i], q[j]);
        return Dot(d, d);
      };
      double best = i < nq ? d2(i) : kInf;
      for (int j = 0; j < nq && best > h2; ++j) best = std::min(best, d2(j));
      h2 = std::max(h2, best);
    }
  };
  directed(a, na, b, nb);
  directed(b, nb, a, na);
  return h2;
}

}  // namespace

/// The points a set is built from, by where they come from: for each sampled delta (a
/// "source": grid sample k has id k, breakpoint slot j has id 1000 + j, so that the slices of
/// two operating points can be matched) the rotors' slice, and the elevons' corners. The
/// set is the convex hull of {r + e}: r a slice point, e an elevon corner (or 0 without
/// airspeed).
/// Source ids from this on are breakpoints (whose deltas move with the thrust).
constexpr int kBreakpointId = 1000;

struct PointSources {
  struct Source {
    int id{0};
    double delta{0.0};
    std::array<double, 4> col0{}, col1{};  ///< wrench of rotor 0 / 1 at Tmax, this delta's tilts
    int count{0};
    std::array<Vec3, 8> points{};  ///< the slice's moments (at most 6 thrust constrained, 8 free)
    /// Where each point is on the cube: corner m (0..7) or the crossing of the edge from
    /// corner m along axis i (8 + 3 m + i): with the id, a name that holds across operating
    /// points while the slice keeps its shape.
    std::array<int, 8> label{};
    double thrust_lo{0.0}, thrust_hi{0.0};  ///< the least and greatest thrust of the cube's corners
  };
  std::pair<double, double> window{0.0, 0.0};
  std::vector<Source> sources;  ///< sorted by id
  int elevon_count{0};          ///< 4 with airspeed and a non-empty slice, else 0
  std::array<Vec3, 8> elevon{};
  bool Empty() const {
    return std::all_of(sources.begin(), sources.end(), [](const Source& x) { return x.count == 0; });
  }
  /// A point's name: its source id, its label in the slice, its elevon corner (-1: none).
  static std::int64_t Key(int id, int label, int elevon) { return (std::int64_t{id} * 32 + label) * 5 + elevon + 1; }
  /// The point of a name, if this generation has it.
  std::optional<Vec3> Find(std::int64_t key) const {
    const int elevon = static_cast<int>(key % 5) - 1;
    const int label = static_cast<int>(key / 5 % 32);
    const int id = static_cast<int>(key / 160);
    const auto it = std::lower_bound(sources.begin(), sources.end(), id, [](const Source& x, int v) { return x.id < v; });
    if (it == sources.end() || it->id != id || (elevon >= 0) != (elevon_count > 0)) return std::nullopt;
    for (int i = 0; i < it->count; ++i) {
      if (it->label[i] == label) return elevon < 0 ? it->points[i] : Add(it->points[i], this->elevon[elevon]);
    }
    return std::nullopt;
  }
};

namespace {

/// Why the set refuses an operating point ("field = value: expected ..."), or nothing.
std::optional<std::string> OperatingPointError(const controller::AllocationConfig& config,
                                               const OperatingPoint& op) {
  const auto refuse = [](const std::string& field, double value, const std::string& expected) {
    return field + " = " + FormatNumber(value) + ": expected " + expected;
  };
  const double t_min = config.tilt_min_rad, t_max = config.tilt_max_rad;
  if (!(op.collective_tilt_rad >= t_min && op.collective_tilt_rad <= t_max)) {
    return refuse("collective_tilt_rad", op.collective_tilt_rad,
                  "a number in [tilt_min_rad, tilt_max_rad] = [" + FormatNumber(t_min) + ", " +
                      FormatNumber(t_max) + "]");
  }
  if (!std::isfinite(op.thrust_N)) return refuse("thrust_N", op.thrust_N, "a finite number");
  if (!(op.airspeed_m_s >= 0.0 && op.airspeed_m_s <= kMaxAirspeed)) {
    return refuse("airspeed_m_s", op.airspeed_m_s, "a number in [0, 340]");
  }
  return std::nullopt;
}

/// A cube vertex within this of the thrust plane is on it [N] (the thrust is a sum of three
/// products of magnitude <= Tmax).
double ThrustTolerance(const controller::AllocationConfig& config) {
  return 64.0 * kEps * 3.0 * config.rotor_max_thrust_N;
}

/// flat_tolerance_Nm of a point set: 1024 epsilon x max(its extent, 3 Tmax (L1 + L2 + L3)).
double FlatTolerance(const controller::AllocationConfig& config, const std::vector<Vec3>& points) {
  const double lever = config.front_rotor_spacing_m + config.front_rotor_offset_m + config.rear_rotor_offset_m;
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
  return 1024.0 * kEps * std::max(extent, 3.0 * config.rotor_max_thrust_N * lever);
}

/// The delta window of controller/allocation.cc at a_c: |delta| <= tilt_diff_max with both
/// front tilts a_c +- delta in [tilt_min, tilt_max].
std::pair<double, double> DeltaWindow(const controller::AllocationConfig& config, double ac) {
  const double dmax = config.tilt_diff_max_rad;
  return {std::max({-dmax, config.tilt_min_rad - ac, ac - config.tilt_max_rad}),
          std::min({dmax, config.tilt_max_rad - ac, ac - config.tilt_min_rad})};
}

}  // namespace

struct Generator {
  const controller::AllocationConfig& config;
  const controller::ControlAllocator<double>& allocator;
  const AttainabilityOptions& options;

  /// The sources at op (op in range, options valid). `same_tilt`: a generation at the same
  /// a_c, whose rotor columns are reused for the deltas it shares (bit for bit).
  void operator()(const OperatingPoint& op, const PointSources* same_tilt, PointSources* g) const;
  /// The sampled deltas at op: add(id, delta) for each, by increasing id.
  template <typename Add>
  void Deltas(const OperatingPoint& op, Add&& add) const;
};

template <typename Add>
void Generator::Deltas(const OperatingPoint& op, Add&& add) const {
  const double ac = op.collective_tilt_rad;
  // (named, not a structured binding: a lambda below captures them, which clang 14 refuses)
  const std::pair<double, double> window = DeltaWindow(config, ac);
  const double d_lo = window.first, d_hi = window.second;
  if (options.fixed_delta_rad) {
    add(0, *options.fixed_delta_rad);
  } else if (d_hi - d_lo > 0.0) {
    const int n = options.delta_samples;
    for (int k = 0; k < n; ++k) {
      add(k, k == n - 1 ? d_hi : d_lo + (d_hi - d_lo) * static_cast<double>(k) / static_cast<double>(n - 1));
    }
  } else {
    add(0, d_lo);  // a window of zero width: one (exact) slice
  }
  const double tmax = config.rotor_max_thrust_N;
  const double u1 = op.thrust_N;
  if (!options.fixed_delta_rad && options.thrust_constrained && d_hi - d_lo > 0.0) {
    // The breakpoints of the slice (thrust constrained): where the plane passes through a
    // cube vertex (b0, b1, b2) in {0, 1}^3, i.e. Tmax (b0 cos a0 + b1 cos a1 + b2 cos g3) = u1,
    // and where a front thrust line is horizontal (cos a_i = 0). There the slice's vertices
    // change edges: their paths in delta have a kink, which sampling on both sides would cut
    // by O(step) instead of the O(step^2) of a smooth path. Between breakpoints each vertex
    // lies on one edge and moves smoothly. Each formula has its own slot (the source id).
    const double cg = std::cos(config.rear_cant_rad), half_pi = 0.5 * std::numbers::pi;
    const auto candidate = [&](int slot, double d) {
      if (d > d_lo && d < d_hi) add(kBreakpointId + slot, d);
    };
    const std::array<double, 4> horizontal{half_pi - ac, -half_pi - ac, ac - half_pi, ac + half_pi};
    for (int j = 0; j < 4; ++j) candidate(j, horizontal[j]);
    for (const int b2 : {0, 1}) {
      const int base = 4 + 6 * b2;
      const double x = u1 / tmax - b2 * cg;
      if (std::abs(x) <= 1.0) {
        const double r = std::acos(x);
        // b0 = 1, b1 = 0: cos(a_c + delta) = x; b0 = 0, b1 = 1: cos(a_c - delta) = x.
        const std::array<double, 4> d{r - ac, -r - ac, ac - r, ac + r};
        for (int j = 0; j < 4; ++j) candidate(base + j, d[j]);
      }
      // b0 = b1 = 1: cos(a_c + delta) + cos(a_c - delta) = 2 cos(a_c) cos(delta) = x.
      const double ca = std::cos(ac);
      if (ca != 0.0 && std::abs(x / (2.0 * ca)) <= 1.0) {
        const double r = std::acos(x / (2.0 * ca));
        candidate(base + 4, r);
        candidate(base + 5, -r);
      }
    }
  }
}

void Generator::operator()(const OperatingPoint& op, const PointSources* same_tilt, PointSources* g) const {
  const double ac = op.collective_tilt_rad;
  g->window = DeltaWindow(config, ac);
  g->sources.clear();
  Deltas(op, [g](int id, double delta) {
    PointSources::Source x;
    x.id = id;
    x.delta = delta;
    g->sources.push_back(x);
  });
  const double tmax = config.rotor_max_thrust_N;
  const double u1 = op.thrust_N;

  // The rotor points, through the allocator's forward map, which is linear in the thrusts
  // at given tilts: the wrench of a thrust setting is the sum of the columns (each rotor at
  // Tmax) scaled by T_i / Tmax.
  const double thrust_tol = ThrustTolerance(config);
  const std::array<double, 4> col2 = allocator.CalcRotorWrench({0.0, 0.0, tmax}, ac, ac);
  std::size_t reuse = 0;
  for (PointSources::Source& x : g->sources) {
    const PointSources::Source* prev = nullptr;
    if (same_tilt != nullptr) {
      while (reuse < same_tilt->sources.size() && same_tilt->sources[reuse].id < x.id) ++reuse;
      if (reuse < same_tilt->sources.size() && same_tilt->sources[reuse].id == x.id &&
          same_tilt->sources[reuse].delta == x.delta) {
        prev = &same_tilt->sources[reuse];
      }
    }
    if (prev != nullptr) {
      x.col0 = prev->col0;
      x.col1 = prev->col1;
    } else {
      x.col0 = allocator.CalcRotorWrench({tmax, 0.0, 0.0}, ac + x.delta, ac - x.delta);
      x.col1 = allocator.CalcRotorWrench({0.0, tmax, 0.0}, ac + x.delta, ac - x.delta);
    }
    const std::array<const std::array<double, 4>*, 3> col{&x.col0, &x.col1, &col2};
    std::array<std::array<double, 4>, 8> wrench{};
    for (int m = 0; m < 8; ++m) {
      for (int i = 0; i < 3; ++i) {
        if (m >> i & 1) {
          for (int j = 0; j < 4; ++j) wrench[m][j] += (*col[i])[j];
        }
      }
    }
    x.count = 0;
    x.thrust_lo = x.thrust_hi = 0.0;
    for (const auto& w : wrench) {
      x.thrust_lo = std::min(x.thrust_lo, w[0]);
      x.thrust_hi = std::max(x.thrust_hi, w[0]);
    }
    const auto push = [&x](const std::array<double, 4>& w, int label) {
      x.label[x.count] = label;
      x.points[x.count++] = {w[1], w[2], w[3]};
    };
    if (!options.thrust_constrained) {
      for (int m = 0; m < 8; ++m) push(wrench[m], m);
      continue;
    }
    // Residual u1 - thrust at each corner: on the plane within rounding, or on one side.
    std::array<double, 8> res{};
    for (int m = 0; m < 8; ++m) {
      res[m] = u1 - wrench[m][0];
      if (std::abs(res[m]) <= thrust_tol) push(wrench[m], m);
    }
    // Each edge whose ends lie strictly on opposite sides crosses the plane once; the
    // thrust is linear along it, so the crossing is where the residual interpolates to 0.
    for (int m = 0; m < 8; ++m) {
      for (int i = 0; i < 3; ++i) {
        if (m >> i & 1) continue;
        const int n = m | (1 << i);
        if (std::abs(res[m]) <= thrust_tol || std::abs(res[n]) <= thrust_tol) continue;
        if ((res[m] > 0.0) == (res[n] > 0.0)) continue;
        if (x.count == 8) continue;  // cannot happen: a plane cuts a cube in a hexagon at most
        const double f = std::clamp(res[m] / (res[m] - res[n]), 0.0, 1.0);
        std::array<double, 4> w = wrench[m];
        for (int j = 0; j < 4; ++j) w[j] += f * (*col[i])[j];
        push(w, 8 + 3 * m + i);
      }
    }
  }

  // The elevons: the corners of their square of deflections at q, added as a Minkowski sum
  // (their moments do not depend on the rotors, and they produce no thrust).
  g->elevon_count = 0;
  if (op.airspeed_m_s > 0.0 && !g->Empty()) {
    const double e = config.elevon_max_rad;
    for (const double el : {-e, e}) {
      for (const double er : {-e, e}) {
        controller::AllocationOutput<double> out;
        out.elevon_rad = {el, er};
        const auto w = allocator.CalcProducedWrench(out, op.airspeed_m_s);
        g->elevon[g->elevon_count++] = {w[1], w[2], w[3]};
      }
    }
  }
}

struct AttainableMomentSet::Impl {
  Impl(const controller::AllocationConfig& c, const AttainabilityOptions& o)
      : config(c), options(o), allocator(c) {}
  controller::AllocationConfig config;
  AttainabilityOptions options;
  controller::ControlAllocator<double> allocator;
  OperatingPoint op;
  PointSources sources;
  std::vector<double> deltas;
  std::size_t point_count{0};
  int dimension{-1};
  double volume{0.0};
  double flat_tol{0.0};
  std::vector<Facet> facets;
  /// Per 3D facet, its polygon (counterclockwise seen from outside); for a flat set of
  /// dimension 2 the one polygon (counterclockwise about flat_normal).
  std::vector<std::vector<Vec3>> polygons;
  Vec3 flat_normal{0.0, 0.0, 1.0};
  std::vector<Vec3> hull_vertices;  ///< the 3D hull's vertices (sorted when built by CGAL)
  std::vector<Vec3> flat_vertices;  ///< extreme points of a flat set (a polygon in order)
  std::vector<Vec3> points;            ///< the generating points, sorted, without repeats
  std::vector<std::int64_t> keys;      ///< their names (PointSources::Key)
  std::vector<std::int64_t> hull_keys;  ///< the hull vertices' names
  std::vector<std::vector<std::size_t>> facet_vertices;  ///< per facet, its polygon's hull vertices

  /// The sources, deltas, speeds and points at op (op and options valid).
  void Generate(const OperatingPoint& at, const PointSources* same_tilt);

  /// For HausdorffBound at the same a_c and no breakpoint (see there): how fast the slices'
  /// points move with the thrust [N m per N] (+infinity when not known), and the elevons'
  /// largest corner moment per unit dynamic pressure [N m per Pa].
  double thrust_speed{kInf};
  double elevon_per_q{0.0};

  Generator generator() const { return {config, allocator, options}; }

  /// Where a moment is against a 3D set: its margin, the facet of the least slack (inside)
  /// or of the nearest point (outside), and the most violated facet.
  struct Location {
    double margin{0.0};
    std::size_t facet{0}, most_violated{0};
  };
  Location Locate(const Vec3& m) const;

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

  // Two triangles of one facet can give vertex sets that differ by a vertex within rounding
  // of flat_tol of their planes: a set all of whose vertices lie within 2 flat_tol of the
  // plane of an earlier one (the same side out) is that facet, merged into it; otherwise
  // the facet would be counted twice in the volume.
  // The plane of a set's best-spread triple: p its first vertex, q the farthest from p, r
  // the farthest from the line pq (first on ties: deterministic); the unit normal outward;
  // nothing for a needle (no three vertices spanning more than flat_tol).
  struct Plane {
    Vec3 p, pq, n;
  };
  const auto plane_of = [&](const std::vector<std::size_t>& on) -> std::optional<Plane> {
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
    if (!(best > flat_tol)) return std::nullopt;
    Vec3 n = Unit(Cross(pq, Sub(verts[ri], p)));
    if (Dot(n, Sub(p, centroid)) < 0.0) n = Scale(-1.0, n);
    return Plane{p, pq, n};
  };
  std::vector<std::vector<std::size_t>> merged;
  std::vector<std::pair<Vec3, Vec3>> planes;  // a point and the unit normal of each merged set
  for (std::vector<std::size_t>& on : sets) {
    const std::optional<Plane> plane = plane_of(on);
    if (!plane) continue;  // a needle
    const Vec3& p = plane->p;
    const Vec3& n = plane->n;
    std::size_t j = 0;
    for (; j < merged.size(); ++j) {
      if (Dot(n, planes[j].second) <= 0.0) continue;
      const bool same = std::all_of(on.begin(), on.end(), [&](std::size_t i) {
        return std::abs(Dot(planes[j].second, Sub(verts[i], planes[j].first))) <= 2.0 * flat_tol;
      });
      if (same) break;
    }
    if (j == merged.size()) {
      merged.push_back(std::move(on));
      planes.emplace_back(p, n);
    } else {
      std::vector<std::size_t> u;
      std::set_union(merged[j].begin(), merged[j].end(), on.begin(), on.end(), std::back_inserter(u));
      merged[j] = std::move(u);
    }
  }

  for (const std::vector<std::size_t>& on : merged) {
    const std::optional<Plane> plane = plane_of(on);  // (a merged set's own, all its vertices)
    if (!plane) continue;
    const Vec3& p = plane->p;
    const Vec3& pq = plane->pq;
    const Vec3& n = plane->n;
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
    // (pq, v, n) is right handed, so the 2D hull's counterclockwise order is counterclockwise
    // seen from outside. (Its points are copies of the projections: matched back to the
    // vertices they project.)
    std::vector<Vec3> face;
    std::vector<std::size_t> face_vertices;
    for (const Point2& q : polygon) {
      const auto it = std::find(in_plane.begin(), in_plane.end(), q);
      const std::size_t vi = on[static_cast<std::size_t>(it - in_plane.begin())];
      face_vertices.push_back(vi);
      face.push_back(verts[vi]);
    }
    polygons.push_back(std::move(face));
    facet_vertices.push_back(std::move(face_vertices));
    double area = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point2& a = polygon[i];
      const Point2& b = polygon[(i + 1) % polygon.size()];
      area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    volume += std::abs(area) * (facets.back().offset - Dot(n, centroid)) / 3.0;
  }
  for (const Vec3& v : verts) {
    const auto it = std::lower_bound(points.begin(), points.end(), v);
    hull_keys.push_back(it != points.end() && *it == v ? keys[static_cast<std::size_t>(it - points.begin())] : -1);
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
    flat_normal = w;  // (u, v, w) right handed: the 2D hull is counterclockwise about w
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

void AttainableMomentSet::Impl::Generate(const OperatingPoint& at, const PointSources* same_tilt) {
  op = at;
  const double ac = at.collective_tilt_rad;
  generator()(at, same_tilt, &sources);
  deltas.clear();
  for (const PointSources::Source& x : sources.sources) deltas.push_back(x.delta);
  std::sort(deltas.begin(), deltas.end());
  deltas.erase(std::unique(deltas.begin(), deltas.end()), deltas.end());
  // (the speeds of HausdorffBound's same-tilt path: a slice's vertex on the cube's edge i
  // moves by |M_i| / |thrust_i| per N of thrust, the column i's moment over its thrust; free
  // slices do not move)
  thrust_speed = 0.0;
  if (options.thrust_constrained) {
    const std::array<double, 4> col2 = allocator.CalcRotorWrench({0.0, 0.0, config.rotor_max_thrust_N}, ac, ac);
    for (const PointSources::Source& x : sources.sources) {
      if (x.id >= kBreakpointId) thrust_speed = kInf;
      for (const std::array<double, 4>* c : {&x.col0, &x.col1, &col2}) {
        const double moment = std::sqrt((*c)[1] * (*c)[1] + (*c)[2] * (*c)[2] + (*c)[3] * (*c)[3]);
        thrust_speed = std::max(thrust_speed, std::abs((*c)[0]) > 0.0 ? moment / std::abs((*c)[0]) : kInf);
      }
    }
  }
  elevon_per_q = 0.0;
  for (const double el : {-config.elevon_max_rad, config.elevon_max_rad}) {
    for (const double er : {-config.elevon_max_rad, config.elevon_max_rad}) {
      controller::AllocationOutput<double> out;
      out.elevon_rad = {el, er};
      const auto w = allocator.CalcProducedWrench(out, 1.0);  // q = rho / 2
      elevon_per_q = std::max(elevon_per_q, std::sqrt(w[1] * w[1] + w[2] * w[2] + w[3] * w[3]) /
                                                (0.5 * config.air_density_kg_m3));
    }
  }
  std::vector<std::pair<Vec3, std::int64_t>> named;
  for (const PointSources::Source& x : sources.sources) {
    for (int i = 0; i < x.count; ++i) {
      if (sources.elevon_count == 0) named.emplace_back(x.points[i], PointSources::Key(x.id, x.label[i], -1));
      for (int e = 0; e < sources.elevon_count; ++e) {
        named.emplace_back(Add(x.points[i], sources.elevon[e]), PointSources::Key(x.id, x.label[i], e));
      }
    }
  }
  // Sorted by coordinates, the smallest name first; repeats (the same point from two names)
  // keep the first.
  std::sort(named.begin(), named.end());
  points.clear();
  keys.clear();
  for (const auto& [p, key] : named) {
    if (!points.empty() && points.back() == p) continue;
    points.push_back(p);
    keys.push_back(key);
  }
  point_count = points.size();
}

AttainableMomentSet::AttainableMomentSet(const model::VehicleParams& params,
                                         const OperatingPoint& op,
                                         const AttainabilityOptions& options)
    : AttainableMomentSet(controller::FromVehicle(params), op, options) {}

AttainableMomentSet::AttainableMomentSet(const controller::AllocationConfig& config,
                                         const OperatingPoint& op,
                                         const AttainabilityOptions& options)
{
  // 1. Inputs.
  controller::ValidateOrThrow(config, "allocation");
  if (const auto error = OperatingPointError(config, op)) {
    throw std::invalid_argument("AttainableMomentSet: " + *error);
  }
  if (!(options.delta_samples >= 2 && options.delta_samples <= kMaxDeltaSamples)) {
    Refuse("delta_samples", options.delta_samples, "an integer in [2, 10000]");
  }
  const double ac = op.collective_tilt_rad;
  impl_ = std::make_unique<Impl>(config, options);
  Impl& s = *impl_;
  s.op = op;
  if (options.fixed_delta_rad) {
    const auto [d_lo, d_hi] = DeltaWindow(config, ac);
    const double d = *options.fixed_delta_rad;
    if (!(d >= d_lo && d <= d_hi)) {
      Refuse("fixed_delta_rad", d,
             "a number in the window [" + FormatNumber(d_lo) + ", " + FormatNumber(d_hi) +
                 "] (tilt_diff_max_rad and the tilt range at collective_tilt_rad " +
                 FormatNumber(ac) + ")");
    }
  }

  // 2. The slices and the elevons' corners, then the points: their Minkowski sum.
  s.Generate(op, nullptr);
  const std::vector<Vec3>& points = s.points;

  // 4. Affine dimension within flat_tol, then the hull.
  s.flat_tol = FlatTolerance(config, points);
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

AttainableMomentSet::AttainableMomentSet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::optional<AttainableMomentSet> AttainableMomentSet::Transport(const OperatingPoint& op) const {
  const Impl& s = *impl_;
  if (s.dimension != 3 || OperatingPointError(s.config, op)) return std::nullopt;
  auto t = std::make_unique<Impl>(s.config, s.options);
  t->Generate(op, op.collective_tilt_rad == s.op.collective_tilt_rad ? &s.sources : nullptr);
  if (t->points.empty()) return std::nullopt;
  t->flat_tol = FlatTolerance(s.config, t->points);
  const double tol = t->flat_tol;
  // The vertices at op, by name.
  t->hull_keys = s.hull_keys;
  t->hull_vertices.reserve(s.hull_keys.size());
  for (const std::int64_t key : s.hull_keys) {
    const std::optional<Vec3> v = key >= 0 ? t->sources.Find(key) : std::nullopt;
    if (!v) return std::nullopt;
    t->hull_vertices.push_back(*v);
  }
  // Each facet: its plane (Newell's normal of the polygon, outward as the old one), its
  // vertices on it and in convex order, and every point inside it.
  Vec3 centroid{0.0, 0.0, 0.0};
  for (const Vec3& v : t->hull_vertices) centroid = Add(centroid, v);
  centroid = Scale(1.0 / static_cast<double>(t->hull_vertices.size()), centroid);
  t->facet_vertices = s.facet_vertices;
  t->facets.reserve(s.facets.size());
  t->polygons.reserve(s.facets.size());
  for (std::size_t j = 0; j < s.facet_vertices.size(); ++j) {
    const std::vector<std::size_t>& fv = s.facet_vertices[j];
    std::vector<Vec3> poly;
    poly.reserve(fv.size());
    for (const std::size_t i : fv) poly.push_back(t->hull_vertices[i]);
    Vec3 area{0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < poly.size(); ++i) area = Add(area, Cross(poly[i], poly[(i + 1) % poly.size()]));
    const double twice_area = Norm(area);
    if (!(twice_area > tol * tol) || poly.size() < 3) return std::nullopt;
    const Vec3 n = Scale(1.0 / twice_area, area);
    if (Dot(n, s.facets[j].normal) <= 0.0) return std::nullopt;
    const double d = Dot(n, poly[0]);
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec3& a = poly[i];
      const Vec3& b = poly[(i + 1) % poly.size()];
      const Vec3& c = poly[(i + 2) % poly.size()];
      if (std::abs(Dot(n, a) - d) > tol) return std::nullopt;
      if (Dot(n, Cross(Sub(b, a), Sub(c, b))) < -tol * Norm(Sub(c, b))) return std::nullopt;
    }
    double offset = -kInf;
    for (const Vec3& p : t->points) offset = std::max(offset, Dot(n, p));
    if (offset - d > tol) return std::nullopt;  // a point beyond the facet: a new vertex
    t->facets.push_back({n, offset});
    t->volume += 0.5 * twice_area * (offset - Dot(n, centroid)) / 3.0;
    t->polygons.push_back(std::move(poly));
  }
  t->dimension = 3;
  return AttainableMomentSet(std::move(t));
}

AttainableMomentSet::~AttainableMomentSet() = default;
AttainableMomentSet::AttainableMomentSet(AttainableMomentSet&&) noexcept = default;
AttainableMomentSet& AttainableMomentSet::operator=(AttainableMomentSet&&) noexcept = default;

double AttainableMomentSet::SignedDistance(const std::array<double, 3>& m) const {
  if (!(std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]))) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Impl& s = *impl_;
  switch (s.dimension) {
    case -1: return -kInf;
    case 0: return -Norm(Sub(m, s.flat_vertices[0]));
    case 1: return -SegmentDistance(m, s.flat_vertices[0], s.flat_vertices[1]);
    case 2: return -PolygonDistance(m, s.flat_vertices, s.flat_normal);
    default: break;
  }
  return s.Locate(m).margin;
}

AttainableMomentSet::Impl::Location AttainableMomentSet::Impl::Locate(const Vec3& m) const {
  // Inside: the least slack is the distance to the boundary. Outside: the nearest point of
  // the hull lies on a facet whose plane m violates (the normal cone there holds m - p),
  // so the distance is the least distance to those facets' polygons.
  Location at;
  double margin = kInf;
  for (std::size_t j = 0; j < facets.size(); ++j) {
    const double slack = facets[j].offset - Dot(facets[j].normal, m);
    if (slack < margin) margin = slack, at.facet = at.most_violated = j;
  }
  if (margin >= 0.0) {
    at.margin = margin;
    return at;
  }
  double distance = kInf;
  for (std::size_t j = 0; j < facets.size(); ++j) {
    const Facet& f = facets[j];
    if (Dot(f.normal, m) - f.offset > 0.0) {
      const double d = PolygonDistance(m, polygons[j], f.normal);
      if (d < distance) distance = d, at.facet = j;
    }
  }
  // (the largest violation is a lower bound on the distance: rounding cannot go below it)
  at.margin = -std::max(distance, -margin);
  return at;
}

std::optional<std::pair<double, double>> AttainableMomentSet::MarginInterval(const std::array<double, 3>& m,
                                                                             const OperatingPoint& op) const {
  const Impl& s = *impl_;
  if (s.dimension != 3 || OperatingPointError(s.config, op)) return std::nullopt;
  if (!(std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]))) return std::nullopt;
  PointSources g;
  g.sources.reserve(s.sources.sources.size());
  s.generator()(op, op.collective_tilt_rad == s.op.collective_tilt_rad ? &s.sources : nullptr, &g);
  if (g.Empty()) return std::nullopt;
  // Each vertex v of this set and a point v' of the set at op (its namesake, or the nearest
  // point of its slice... of any slice): |v - v'| bounds how far v is from that set.
  std::vector<double> disp(s.hull_vertices.size());
  for (std::size_t i = 0; i < disp.size(); ++i) {
    const Vec3& v = s.hull_vertices[i];
    const std::optional<Vec3> w = s.hull_keys[i] >= 0 ? g.Find(s.hull_keys[i]) : std::nullopt;
    double d = w ? Norm(Sub(v, *w)) : kInf;
    if (!w) {
      for (const PointSources::Source& x : g.sources) {
        for (int a = 0; a < x.count; ++a) {
          if (g.elevon_count == 0) d = std::min(d, Norm(Sub(v, x.points[a])));
          for (int e = 0; e < g.elevon_count; ++e) d = std::min(d, Norm(Sub(v, Add(x.points[a], g.elevon[e]))));
        }
      }
    }
    disp[i] = d;
  }
  const auto facet_disp = [&](std::size_t j) {
    double d = 0.0;
    for (const std::size_t i : s.facet_vertices[j]) d = std::max(d, disp[i]);
    return d;
  };
  // The support of the set at op in a direction: the largest n . p over its points.
  const auto support = [&g](const Vec3& n) {
    double h = -kInf;
    for (const PointSources::Source& x : g.sources) {
      for (int a = 0; a < x.count; ++a) {
        if (g.elevon_count == 0) h = std::max(h, Dot(n, x.points[a]));
        for (int e = 0; e < g.elevon_count; ++e) h = std::max(h, Dot(n, Add(x.points[a], g.elevon[e])));
      }
    }
    return h;
  };
  const Impl::Location at = s.Locate(m);
  double lo = 0.0, hi = 0.0;
  if (at.margin >= 0.0) {
    // Inside. Lower: for a direction u in the normal cone of vertex v, h'(u) >= u . v' >=
    // h(u) - |v - v'|, and u . (v - m) >= the least slack of v's facets (m inside): so the
    // margin at op is at least min over facets of (slack - the largest |v - v'| of its
    // vertices). Upper: the margin at op is at most h'(n) - n . m for any unit n (n: the
    // nearest facet's normal).
    lo = kInf;
    for (std::size_t j = 0; j < s.facets.size(); ++j) {
      lo = std::min(lo, s.facets[j].offset - Dot(s.facets[j].normal, m) - facet_disp(j));
    }
    hi = support(s.facets[at.facet].normal) - Dot(s.facets[at.facet].normal, m);
  } else {
    // Outside. Lower: the nearest point p = sum l_i v_i of the nearest facet's polygon has
    // sum l_i v'_i in the set at op, within the largest |v_i - v'_i| of p. Upper: the
    // distance at op is at least n . m - h'(n) (n: the most violated facet's normal).
    lo = at.margin - facet_disp(at.facet);
    const Vec3& n = s.facets[at.most_violated].normal;
    hi = -(Dot(n, m) - support(n));
  }
  const double rounding = 4.0 * s.flat_tol;
  return std::pair{lo - rounding, std::max(lo, hi) + rounding};
}

double AttainableMomentSet::HausdorffBound(const OperatingPoint& op) const {
  const Impl& s = *impl_;
  if (op.collective_tilt_rad == s.op.collective_tilt_rad && op.thrust_N == s.op.thrust_N &&
      op.airspeed_m_s == s.op.airspeed_m_s) {
    return 0.0;
  }
  if (OperatingPointError(s.config, op)) return kInf;
  const double rounding = 4.0 * s.flat_tol;
  if (op.collective_tilt_rad == s.op.collective_tilt_rad && s.thrust_speed < kInf) {
    // The same tilt and no breakpoint delta: the same slices' deltas, with the thrust plane
    // moved. As u1 moves, each vertex of a slice runs along a cube edge (and, through a
    // cube corner, on along another), continuously, at the edge's speed: so the slices at
    // the two thrusts are within thrust_speed |du1| of each other, provided each slice is
    // non-empty at both or at neither (its thrust range is an interval). The elevons'
    // corners scale with q. No trigonometry, no points: O(deltas).
    std::size_t n = 0;
    bool breakpoint = false;
    s.generator().Deltas(op, [&](int id, double) {
      ++n;
      breakpoint = breakpoint || id >= kBreakpointId;
    });
    const double tol = 2.0 * ThrustTolerance(s.config), u1 = op.thrust_N;
    bool same = !breakpoint && n == s.sources.sources.size();
    for (const PointSources::Source& x : s.sources.sources) {
      if (!same) break;
      const bool near_end = std::abs(u1 - x.thrust_lo) <= tol || std::abs(u1 - x.thrust_hi) <= tol;
      same = !near_end && (x.count > 0) == (u1 > x.thrust_lo && u1 < x.thrust_hi);
    }
    if (same) {
      if (s.sources.Empty()) return 0.0;
      const double half_rho = 0.5 * s.config.air_density_kg_m3;
      const double dq = half_rho * std::abs(op.airspeed_m_s * op.airspeed_m_s - s.op.airspeed_m_s * s.op.airspeed_m_s);
      return s.thrust_speed * (std::abs(u1 - s.op.thrust_N) + tol) + s.elevon_per_q * dq + rounding;
    }
  }
  PointSources g;
  g.sources.reserve(s.sources.sources.size());
  s.generator()(op, op.collective_tilt_rad == s.op.collective_tilt_rad ? &s.sources : nullptr, &g);
  const auto& a = s.sources.sources;
  const auto& b = g.sources;
  if (a.size() != b.size()) return kInf;
  double h2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || (a[i].count == 0) != (b[i].count == 0)) return kInf;
    h2 = HausdorffSquared(a[i].points, a[i].count, b[i].points, b[i].count, h2);
  }
  if (s.sources.Empty()) return 0.0;  // both empty
  // The elevons' corners, or the origin without them (the Minkowski sum with {0}).
  const std::array<Vec3, 8> origin{};
  const bool ea = s.sources.elevon_count > 0, eb = g.elevon_count > 0;
  const double e2 = HausdorffSquared(ea ? s.sources.elevon : origin, ea ? s.sources.elevon_count : 1,
                                     eb ? g.elevon : origin, eb ? g.elevon_count : 1, 0.0);
  return std::sqrt(h2) + std::sqrt(e2) + rounding;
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
std::pair<double, double> AttainableMomentSet::delta_window() const { return impl_->sources.window; }
const std::vector<double>& AttainableMomentSet::deltas() const { return impl_->deltas; }
double AttainableMomentSet::flat_tolerance_Nm() const { return impl_->flat_tol; }

std::vector<std::array<double, 3>> AttainableMomentSet::Vertices() const {
  return impl_->dimension < 3 ? impl_->flat_vertices : impl_->hull_vertices;
}

namespace {
[[noreturn]] void RefuseTrajectory(const std::string& what) {
  throw std::invalid_argument("CheckTrajectoryAttainability: " + what);
}
}  // namespace

TrajectoryAttainability CheckTrajectoryAttainability(const controller::AllocationConfig& config,
                                                     const std::vector<AttainabilityQuery>& samples,
                                                     const TrajectoryCheckOptions& options) {
  const auto refuse = RefuseTrajectory;
  if (samples.empty()) refuse("expected at least one sample, got 0");
  if (!(options.reuse_fraction >= 0.0 && options.reuse_fraction < 1.0)) {
    refuse("reuse_fraction = " + FormatNumber(options.reuse_fraction) + ": expected a number in [0, 1)");
  }
  if (!(options.worst_margin_resolution_Nm >= 0.0 && options.worst_margin_resolution_Nm < kInf)) {
    refuse("worst_margin_resolution_Nm = " + FormatNumber(options.worst_margin_resolution_Nm) +
           ": expected a finite number >= 0");
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = samples[k].t_s;
    if (!std::isfinite(t) || (k > 0 && !(t > samples[k - 1].t_s))) {
      refuse("expected finite, strictly increasing times, got t[" + std::to_string(k) + "] = " +
             FormatNumber(t) + (k > 0 ? " after " + FormatNumber(samples[k - 1].t_s) : ""));
    }
  }
  const auto op_of = [](const AttainabilityQuery& q) {
    return OperatingPoint{q.collective_tilt_rad, q.thrust_N, q.airspeed_m_s};
  };
  const auto finite = [](const std::array<double, 3>& m) {
    return std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]);
  };

  TrajectoryAttainability r;
  r.samples.resize(samples.size());
  // The margin of sample k from `set` if it decides: an interval on the margin of the
  // sample's own set whose half-width is within reuse_fraction of its centre's magnitude,
  // from the set's HausdorffBound (cheap) or else its MarginInterval (local, tighter). A
  // non-finite command is outside whatever the set: -infinity, exactly.
  const auto bounded = [&](const AttainableMomentSet& set, std::size_t k) -> std::optional<AttainabilitySample> {
    const AttainabilityQuery& q = samples[k];
    AttainabilitySample out{q.t_s, -kInf, 0.0, false, set.IsEmpty()};
    if (!finite(q.moment_Nm)) return out;
    const double eps = set.HausdorffBound(op_of(q));
    out.margin_Nm = set.SignedDistance(q.moment_Nm);
    out.margin_bound_Nm = eps;
    const auto decides = [&options](const AttainabilitySample& x) {
      return x.margin_bound_Nm == 0.0 ||
             (x.margin_bound_Nm < kInf && x.margin_bound_Nm <= options.reuse_fraction * std::abs(x.margin_Nm));
    };
    if (decides(out)) return out;
    if (const auto iv = set.MarginInterval(q.moment_Nm, op_of(q))) {
      out.margin_Nm = 0.5 * (iv->first + iv->second);
      out.margin_bound_Nm = 0.5 * (iv->second - iv->first);
      if (out.margin_bound_Nm > 0.0 && decides(out)) return out;
    }
    return std::nullopt;
  };
  const auto exact = [&](const AttainableMomentSet& set, std::size_t k) {
    AttainabilitySample out = *bounded(set, k);  // the set's own operating point: bound 0
    out.set_built = true;
    return out;
  };

  // The sets made so far, most recently useful first (at most kPool). A sample tries the
  // kTries nearest to its operating point (a rough N m-per-unit scale of how far the set
  // moves: only the order of the tries depends on it, the bound is HausdorffBound's); when
  // none decides it gets a set of its own: transported from one of those when its
  // structure still holds there (AttainableMomentSet::Transport), else built.
  constexpr std::size_t kPool = 8, kTries = 2;
  std::vector<AttainableMomentSet> pool;
  const double tmax = config.rotor_max_thrust_N;
  const double lever = config.front_rotor_spacing_m + config.front_rotor_offset_m + config.rear_rotor_offset_m;
  const auto ranked = [&](std::size_t k) {
    const OperatingPoint op = op_of(samples[k]);
    std::array<std::pair<double, std::size_t>, kPool> order{};
    for (std::size_t i = 0; i < pool.size(); ++i) {
      const OperatingPoint& b = pool[i].operating_point();
      order[i] = {3.0 * tmax * lever * std::abs(op.collective_tilt_rad - b.collective_tilt_rad) +
                      lever * std::abs(op.thrust_N - b.thrust_N) + std::abs(op.airspeed_m_s - b.airspeed_m_s),
                  i};
    }
    std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(pool.size()));
    return order;
  };
  const auto own = [&](std::size_t k) {
    const auto order = ranked(k);
    std::optional<AttainableMomentSet> set;
    for (std::size_t j = 0; j < std::min(kTries, pool.size()) && options.transport && !set; ++j) {
      set = pool[order[j].second].Transport(op_of(samples[k]));
    }
    if (set) {
      ++r.sets_transported;
    } else {
      try {
        set.emplace(config, op_of(samples[k]), options.set);
      } catch (const std::invalid_argument& e) {
        refuse("sample " + std::to_string(k) + " (t = " + FormatNumber(samples[k].t_s) + " s): " + e.what());
      }
    }
    ++r.sets_built;
    pool.insert(pool.begin(), std::move(*set));
    if (pool.size() > kPool) pool.pop_back();
    return exact(pool.front(), k);
  };
  const auto serve = [&](std::size_t k) {
    const auto order = ranked(k);
    for (std::size_t j = 0; j < std::min(kTries, pool.size()); ++j) {
      const std::size_t i = order[j].second;
      if (const std::optional<AttainabilitySample> out = bounded(pool[i], k)) {
        std::rotate(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(i), pool.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        return *out;
      }
    }
    return own(k);
  };

  // 1. Each sample on a set built before, or on a set of its own where none can decide.
  for (std::size_t k = 0; k < samples.size(); ++k) r.samples[k] = serve(k);

  // 2. The worst margin: the least of those computed on their own set (bound 0), after
  // serving again, lowest first, every sample whose interval reaches more than the
  // resolution below it, by a tighter set or one of its own (neighbours in time are near in
  // operating point, so a set built for one candidate serves the next ones).
  const auto lower = [&r](std::size_t k) { return r.samples[k].margin_Nm - r.samples[k].margin_bound_Nm; };
  double worst = kInf;
  for (const AttainabilitySample& x : r.samples) {
    if (x.margin_bound_Nm == 0.0) worst = std::min(worst, x.margin_Nm);
  }
  const double resolution = options.worst_margin_resolution_Nm;
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (r.samples[k].margin_bound_Nm > 0.0 && lower(k) < worst - resolution) candidates.push_back(k);
  }
  // (the lowest first, to bring `worst` down; then in order of operating point, so that each
  // is near the one before and its set transports)
  const auto by_lower = [&lower](std::size_t a, std::size_t b) { return lower(a) < lower(b); };
  std::stable_sort(candidates.begin(), candidates.end(), by_lower);
  const auto by_op = [&samples](std::size_t a, std::size_t b) {
    const auto key = [&samples](std::size_t k) {
      return std::tuple{samples[k].collective_tilt_rad, samples[k].airspeed_m_s, samples[k].thrust_N, k};
    };
    return key(a) < key(b);
  };
  if (candidates.size() > 1) std::sort(candidates.begin() + 1, candidates.end(), by_op);
  for (const std::size_t k : candidates) {
    if (!(lower(k) < worst - resolution)) continue;
    AttainabilitySample& x = r.samples[k];
    for (std::size_t i = 0; i < pool.size() && lower(k) < worst - resolution; ++i) {
      const std::optional<AttainabilitySample> y = bounded(pool[i], k);
      if (y && y->margin_bound_Nm < x.margin_bound_Nm) x = *y;
    }
    if (!(lower(k) < worst - resolution)) continue;
    x = own(k);
    worst = std::min(worst, x.margin_Nm);
  }

  // 3. The totals.
  r.worst_margin_Nm = kInf;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const AttainabilitySample& x = r.samples[k];
    const double t = samples[k].t_s;
    const double duration = k + 1 < samples.size() ? samples[k + 1].t_s - t
                            : k > 0               ? t - samples[k - 1].t_s
                                                  : 0.0;
    if (x.margin_Nm < 0.0) {
      r.time_outside_s += duration;
      ++r.samples_outside;
      if (!r.first_outside_s) r.first_outside_s = t;
      if (x.set_empty) r.time_empty_s += duration;
    }
    if (x.margin_bound_Nm > 0.0) {
      ++r.samples_bounded;
    } else if (x.margin_Nm < r.worst_margin_Nm) {
      r.worst_margin_Nm = x.margin_Nm;
      r.worst_margin_t_s = t;
    }
  }
  return r;
}

}  // namespace tricert::verify
