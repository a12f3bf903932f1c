#include "optimize/benchmark_functions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>
#include <pagmo/problems/cec2014.hpp>

#include "common/rng.h"
#include "common/validate.h"

namespace tricert::optimize {

namespace {

constexpr int kMaxDim = 100;  // the largest of kBenchmarkDims: the work vector lives on the stack

/// g(z) of a classic function, minimum g(0) = 0; `w` are its precomputed per-coordinate
/// weights (the elliptic function's 10^(6 i / (D - 1)); empty for the others).
using BaseFunction = double (*)(const double* z, int n, const std::vector<double>& w);

double Sphere(const double* z, int n, const std::vector<double>&) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += z[i] * z[i];
  return s;
}

/// High-conditioned elliptic (CEC 2014 F1's base): sum 10^(6 i / (D - 1)) z_i^2.
double Elliptic(const double* z, int n, const std::vector<double>& w) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += w[static_cast<std::size_t>(i)] * z[i] * z[i];
  return s;
}

/// Rosenbrock about its optimum: y = z + 1 in sum 100 (y_i^2 - y_{i+1})^2 + (y_i - 1)^2,
/// written as (z_i^2 + 2 z_i - z_{i+1}) and z_i so that g(0) is exactly 0.
double Rosenbrock(const double* z, int n, const std::vector<double>&) {
  double s = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const double a = z[i] * z[i] + 2.0 * z[i] - z[i + 1];
    s += 100.0 * a * a + z[i] * z[i];
  }
  return s;
}

/// Rastrigin: sum z^2 - 10 cos(2 pi z) + 10 = sum z^2 + 20 sin^2(pi z).
double Rastrigin(const double* z, int n, const std::vector<double>&) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double sn = std::sin(std::numbers::pi * z[i]);
    s += z[i] * z[i] + 20.0 * sn * sn;
  }
  return s;
}

/// Ackley: 20 (1 - exp(-0.2 sqrt(mean z^2))) + (e - exp(mean cos(2 pi z))), e = exp(1)
/// computed the same way as the second exponential, so that g(0) is exactly 0.
double Ackley(const double* z, int n, const std::vector<double>&) {
  double s2 = 0.0, sc = 0.0;
  for (int i = 0; i < n; ++i) {
    s2 += z[i] * z[i];
    sc += std::cos(2.0 * std::numbers::pi * z[i]);
  }
  const double dn = static_cast<double>(n);
  return 20.0 * (1.0 - std::exp(-0.2 * std::sqrt(s2 / dn))) + (std::exp(1.0) - std::exp(sc / dn));
}

/// Griewank: sum z^2 / 4000 + (1 - prod cos(z_i / sqrt(i + 1))).
double Griewank(const double* z, int n, const std::vector<double>&) {
  double s = 0.0, p = 1.0;
  for (int i = 0; i < n; ++i) {
    s += z[i] * z[i];
    p *= std::cos(z[i] / std::sqrt(static_cast<double>(i + 1)));
  }
  return s / 4000.0 + (1.0 - p);
}

/// Levy (Laguna and Marti's form) about its optimum x = 1: w = 1 + z / 4,
/// sin^2(pi w_1) + sum_{i<D} (w_i - 1)^2 (1 + 10 sin^2(pi w_i + 1)) + (w_D - 1)^2 (1 + sin^2(2 pi w_D)),
/// with sin(pi w) = -sin(pi z / 4), sin(2 pi w) = sin(pi z / 2) and w - 1 = z / 4.
double Levy(const double* z, int n, const std::vector<double>&) {
  const double pi = std::numbers::pi;
  const double s1 = std::sin(pi * z[0] / 4.0);
  double s = s1 * s1;
  for (int i = 0; i + 1 < n; ++i) {
    const double a = z[i] / 4.0;
    const double sn = std::sin(pi * (1.0 + a) + 1.0);
    s += a * a * (1.0 + 10.0 * sn * sn);
  }
  const double a = z[n - 1] / 4.0;
  const double sn = std::sin(pi * z[n - 1] / 2.0);
  return s + a * a * (1.0 + sn * sn);
}

struct ClassicSpec {
  const char* name;
  const char* description;
  double half_width;    ///< box [-h, h]^D
  std::uint64_t seed;   ///< of the shift and the rotation (fixed: the problem is data)
  BaseFunction g;
};

// Boxes as the literature states them (Yao, Liu, Lin 1999; Jamil and Yang 2013); the seeds
// are arbitrary and fixed once (1501..1507, issue 15).
constexpr ClassicSpec kClassic[] = {
    {"sphere", "shifted rotated sphere", 100.0, 1501, Sphere},
    {"elliptic", "shifted rotated high-conditioned elliptic (condition 1e6)", 100.0, 1502, Elliptic},
    {"rosenbrock", "shifted rotated Rosenbrock", 30.0, 1503, Rosenbrock},
    {"rastrigin", "shifted rotated Rastrigin", 5.12, 1504, Rastrigin},
    {"ackley", "shifted rotated Ackley", 32.768, 1505, Ackley},
    {"griewank", "shifted rotated Griewank", 600.0, 1506, Griewank},
    {"levy", "shifted rotated Levy", 10.0, 1507, Levy},
};

// CEC 2014 (technical report 201311, Table I).
constexpr const char* kCecDescriptions[30] = {
    "CEC 2014 F1: rotated high-conditioned elliptic",
    "CEC 2014 F2: rotated bent cigar",
    "CEC 2014 F3: rotated discus",
    "CEC 2014 F4: shifted rotated Rosenbrock",
    "CEC 2014 F5: shifted rotated Ackley",
    "CEC 2014 F6: shifted rotated Weierstrass",
    "CEC 2014 F7: shifted rotated Griewank",
    "CEC 2014 F8: shifted Rastrigin",
    "CEC 2014 F9: shifted rotated Rastrigin",
    "CEC 2014 F10: shifted Schwefel",
    "CEC 2014 F11: shifted rotated Schwefel",
    "CEC 2014 F12: shifted rotated Katsuura",
    "CEC 2014 F13: shifted rotated HappyCat",
    "CEC 2014 F14: shifted rotated HGBat",
    "CEC 2014 F15: shifted rotated expanded Griewank plus Rosenbrock",
    "CEC 2014 F16: shifted rotated expanded Scaffer F6",
    "CEC 2014 F17: hybrid function 1 (N = 3)",
    "CEC 2014 F18: hybrid function 2 (N = 3)",
    "CEC 2014 F19: hybrid function 3 (N = 4)",
    "CEC 2014 F20: hybrid function 4 (N = 4)",
    "CEC 2014 F21: hybrid function 5 (N = 5)",
    "CEC 2014 F22: hybrid function 6 (N = 5)",
    "CEC 2014 F23: composition function 1 (N = 5); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F24: composition function 2 (N = 3); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F25: composition function 3 (N = 3); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F26: composition function 4 (N = 5); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F27: composition function 5 (N = 5); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F28: composition function 6 (N = 5); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F29: composition function 7 (N = 3); f(0) - f* = 200, a local optimum at the box centre",
    "CEC 2014 F30: composition function 8 (N = 3); f(0) - f* = 200, a local optimum at the box centre",
};

constexpr std::string_view kCecPrefix = "cec14_f";

const ClassicSpec* FindClassic(std::string_view name) {
  for (const auto& c : kClassic) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

/// The CEC 2014 function number of "cec14_fN", 0 when `name` is not one.
unsigned CecId(std::string_view name) {
  if (name.substr(0, kCecPrefix.size()) != kCecPrefix) return 0;
  const std::string_view digits = name.substr(kCecPrefix.size());
  if (digits.empty() || digits.size() > 2 || digits[0] == '0') return 0;
  unsigned id = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return 0;
    id = id * 10 + static_cast<unsigned>(c - '0');
  }
  return id >= 1 && id <= 30 ? id : 0;
}

bool DimSupported(int dim) {
  return std::find(std::begin(kBenchmarkDims), std::end(kBenchmarkDims), dim) != std::end(kBenchmarkDims);
}

// Streams of the shift and the rotation of one dimension (the seed names the function).
constexpr std::uint64_t ShiftStream(int dim) { return static_cast<std::uint64_t>(dim) * 4; }
constexpr std::uint64_t RotationStream(int dim) { return static_cast<std::uint64_t>(dim) * 4 + 1; }

std::vector<double> ShiftOf(const ClassicSpec& c, int dim) {
  const CounterRng rng(c.seed, ShiftStream(dim));
  std::vector<double> o(static_cast<std::size_t>(dim));
  for (int d = 0; d < dim; ++d) o[static_cast<std::size_t>(d)] = 0.8 * c.half_width * (2.0 * rng.Uniform(static_cast<std::uint64_t>(d)) - 1.0);
  return o;
}

/// What a classic objective reads: constant once made.
struct ClassicData {
  int dim;
  std::vector<double> shift;
  std::vector<double> rotation_cm;  ///< R column-major: z += R(:, j) (x_j - o_j), vectorisable
  std::vector<double> weights;
  BaseFunction g;
};

double EvaluateClassic(const ClassicData& c, std::span<const double> x) {
  if (static_cast<int>(x.size()) != c.dim) {
    throw std::invalid_argument("benchmark objective: " + std::to_string(x.size()) + " coordinates, expected " +
                                std::to_string(c.dim));
  }
  double z[kMaxDim] = {};
  const int n = c.dim;
  for (int j = 0; j < n; ++j) {
    const double dj = x[static_cast<std::size_t>(j)] - c.shift[static_cast<std::size_t>(j)];
    const double* col = c.rotation_cm.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(n);
    for (int i = 0; i < n; ++i) z[i] += col[i] * dj;
  }
  return c.g(z, n, c.weights);
}

/// pagmo::cec2014 writes work vectors in its const fitness: one instance per thread and
/// (function, dimension), made on first use.
double EvaluateCec(unsigned id, int dim, std::span<const double> x) {
  thread_local std::map<std::pair<unsigned, int>, std::unique_ptr<pagmo::cec2014>> instances;
  thread_local pagmo::vector_double buffer;
  std::unique_ptr<pagmo::cec2014>& p = instances[{id, dim}];
  if (!p) p = std::make_unique<pagmo::cec2014>(id, static_cast<unsigned>(dim));
  if (static_cast<int>(x.size()) != dim) {
    throw std::invalid_argument("benchmark objective: " + std::to_string(x.size()) + " coordinates, expected " +
                                std::to_string(dim));
  }
  buffer.assign(x.begin(), x.end());
  return p->fitness(buffer)[0];
}

std::string DimsText() {
  std::string s;
  for (int d : kBenchmarkDims) s += (s.empty() ? "" : ", ") + std::to_string(d);
  return s;
}

}  // namespace

const std::vector<std::string>& ClassicBenchmarkNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : kClassic) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

const std::vector<std::string>& Cec2014BenchmarkNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int i = 1; i <= 30; ++i) v.push_back(std::string(kCecPrefix) + std::to_string(i));
    return v;
  }();
  return names;
}

const std::vector<std::string>& BenchmarkNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v = ClassicBenchmarkNames();
    v.insert(v.end(), Cec2014BenchmarkNames().begin(), Cec2014BenchmarkNames().end());
    return v;
  }();
  return names;
}

bool IsBenchmarkName(std::string_view name) { return FindClassic(name) != nullptr || CecId(name) != 0; }

bool BenchmarkDefinedAt(std::string_view name, int dim) {
  if (!IsBenchmarkName(name) || !DimSupported(dim)) return false;
  const unsigned id = CecId(name);
  const bool no_d2 = (id >= 17 && id <= 22) || id == 29 || id == 30;
  return !(dim == 2 && no_d2);
}

std::vector<double> RandomRotation(int dim, std::uint64_t seed, std::uint64_t stream) {
  CheckInteger("rotation", "dim", dim, 1, kMaxDim);
  const CounterRng rng(seed, stream);
  Eigen::MatrixXd a(dim, dim);
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j < dim; ++j) a(i, j) = rng.Normal(static_cast<std::uint64_t>(i) * static_cast<std::uint64_t>(dim) + static_cast<std::uint64_t>(j));
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(dim, dim);
  const Eigen::MatrixXd& r = qr.matrixQR();
  for (int j = 0; j < dim; ++j) {
    if (r(j, j) < 0.0) q.col(j) = -q.col(j);
  }
  std::vector<double> out(static_cast<std::size_t>(dim) * static_cast<std::size_t>(dim));
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j < dim; ++j) out[static_cast<std::size_t>(i * dim + j)] = q(i, j);
  }
  return out;
}

std::vector<double> BenchmarkShift(std::string_view name, int dim) {
  const ClassicSpec* c = FindClassic(name);
  if (c == nullptr) FailField("", "functions", Quoted(name), "a classic function (no shift of its own otherwise)");
  CheckInteger("", "dims", dim, 1, kMaxDim);
  return ShiftOf(*c, dim);
}

std::vector<double> BenchmarkRotation(std::string_view name, int dim) {
  const ClassicSpec* c = FindClassic(name);
  if (c == nullptr) FailField("", "functions", Quoted(name), "a classic function (no rotation of its own otherwise)");
  return RandomRotation(dim, c->seed, RotationStream(dim));
}

BenchmarkProblem MakeBenchmark(std::string_view name, int dim, std::string_view field) {
  if (!IsBenchmarkName(name)) {
    std::string list;
    for (const auto& n : ClassicBenchmarkNames()) list += n + ", ";
    FailField("", field, Quoted(name), "one of " + list + "cec14_f1 ... cec14_f30");
  }
  if (!BenchmarkDefinedAt(name, dim)) {
    FailField("", "dims", std::to_string(dim),
              "one of " + DimsText() + (DimSupported(dim) ? " except 2 (" + std::string(name) + " is not defined there)" : ""));
  }
  BenchmarkProblem p;
  p.name = std::string(name);
  p.dim = dim;
  if (const ClassicSpec* c = FindClassic(name)) {
    p.description = c->description;
    p.box.lower.assign(static_cast<std::size_t>(dim), -c->half_width);
    p.box.upper.assign(static_cast<std::size_t>(dim), c->half_width);
    p.f_star = 0.0;
    auto data = std::make_shared<ClassicData>();
    data->dim = dim;
    data->shift = ShiftOf(*c, dim);
    const std::vector<double> r = RandomRotation(dim, c->seed, RotationStream(dim));
    data->rotation_cm.resize(r.size());
    for (int i = 0; i < dim; ++i) {
      for (int j = 0; j < dim; ++j) data->rotation_cm[static_cast<std::size_t>(j * dim + i)] = r[static_cast<std::size_t>(i * dim + j)];
    }
    data->g = c->g;
    if (c->g == Elliptic) {
      for (int i = 0; i < dim; ++i) data->weights.push_back(dim == 1 ? 1.0 : std::pow(1e6, static_cast<double>(i) / (dim - 1)));
    }
    p.objective = [data = std::shared_ptr<const ClassicData>(data)](std::span<const double> x) { return EvaluateClassic(*data, x); };
    return p;
  }
  const unsigned id = CecId(name);
  p.description = kCecDescriptions[id - 1];
  p.box.lower.assign(static_cast<std::size_t>(dim), -100.0);
  p.box.upper.assign(static_cast<std::size_t>(dim), 100.0);
  p.f_star = 100.0 * id;
  p.objective = [id, dim](std::span<const double> x) { return EvaluateCec(id, dim, x); };
  return p;
}

}  // namespace tricert::optimize
