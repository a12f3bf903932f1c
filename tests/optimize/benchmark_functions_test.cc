// The benchmark registry (optimize/benchmark_functions.h): every function's optimum is where
// and what it says, away from the origin and the box centre; the rotations are orthogonal;
// the classic formulas agree with their textbook forms; CEC 2014 comes from pagmo2.
#include "optimize/benchmark_functions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include <pagmo/problems/cec2014.hpp>

#include "common/errors.h"
#include "common/rng.h"
#include "tests/common/compare.h"

namespace tricert::optimize {
namespace {

using tricert::testing::CompareNear;

/// Uniform points of the box from a fixed stream.
std::vector<std::vector<double>> SamplePoints(const Box& box, int n, std::uint64_t stream) {
  const CounterRng rng(99, stream);
  std::vector<std::vector<double>> pts;
  std::uint64_t k = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<double> x(box.lower.size());
    for (std::size_t d = 0; d < x.size(); ++d) x[d] = box.lower[d] + rng.Uniform(k++) * (box.upper[d] - box.lower[d]);
    pts.push_back(x);
  }
  return pts;
}

/// x = o + R^T z: the point where R (x - o) = z.
std::vector<double> PointOf(const std::vector<double>& o, const std::vector<double>& r, const std::vector<double>& z) {
  const std::size_t n = o.size();
  std::vector<double> x(o);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) x[j] += r[i * n + j] * z[i];
  }
  return x;
}

double Value(const BenchmarkProblem& p, const std::vector<double>& x) { return p.objective(std::span<const double>(x)); }

TEST(BenchmarkFunctions, EachClassicFunctionIsMinimalAtItsShiftAndLargerElsewhere) {
  for (const auto& name : ClassicBenchmarkNames()) {
    for (int dim : {2, 10, 30}) {
      // GIVEN the function at its shift o
      const BenchmarkProblem p = MakeBenchmark(name, dim);
      const std::vector<double> o = BenchmarkShift(name, dim);
      // THEN f(o) = f* to 1e-12 relative (exactly, by construction)
      EXPECT_TRUE(CompareNear(Value(p, o), p.f_star, 1e-12, 1e-12)) << name << " D=" << dim;
      EXPECT_EQ(Value(p, o), p.f_star) << name << " D=" << dim;
      // AND larger at 300 random points of the box and at small steps away from o
      for (const auto& x : SamplePoints(p.box, 300, static_cast<std::uint64_t>(dim))) EXPECT_GT(Value(p, x), p.f_star) << name;
      const CounterRng rng(7, static_cast<std::uint64_t>(dim));
      for (int k = 0; k < 20; ++k) {
        std::vector<double> x = o;
        for (int d = 0; d < dim; ++d) x[d] += 1e-3 * (p.box.upper[d] - p.box.lower[d]) * (rng.Uniform(static_cast<std::uint64_t>(k * dim + d)) - 0.5);
        EXPECT_GT(Value(p, x), p.f_star) << name << " D=" << dim << " step " << k;
      }
    }
  }
}

TEST(BenchmarkFunctions, TheShiftIsInsideTheBoxAwayFromTheOriginAndTheCentre) {
  for (const auto& name : ClassicBenchmarkNames()) {
    for (int dim : {2, 10, 30}) {
      const BenchmarkProblem p = MakeBenchmark(name, dim);
      const std::vector<double> o = BenchmarkShift(name, dim);
      ASSERT_EQ(o.size(), static_cast<std::size_t>(dim));
      double norm2 = 0.0;
      const double half = (p.box.upper[0] - p.box.lower[0]) / 2.0;
      for (int d = 0; d < dim; ++d) {
        const double c = (p.box.upper[d] + p.box.lower[d]) / 2.0;
        EXPECT_LE(std::abs(o[d] - c), 0.8 * half) << name;  // inside [-0.8, 0.8] of the half box
        norm2 += (o[d] - c) * (o[d] - c);
      }
      EXPECT_EQ((p.box.upper[0] + p.box.lower[0]) / 2.0, 0.0);  // the centre is the origin here
      // THEN its distance from the centre is a fair part of the box (a uniform shift's mean
      // is 0.46 half sqrt(D); the smallest here, levy at D = 2, is 0.16), never near 0.
      EXPECT_GT(std::sqrt(norm2), 0.1 * half * std::sqrt(static_cast<double>(dim))) << name << " D=" << dim;
      // AND the centre is no optimum: f there is well above f*
      EXPECT_GT(Value(p, std::vector<double>(static_cast<std::size_t>(dim), 0.0)), p.f_star + 1e-3) << name;
    }
  }
}

TEST(BenchmarkFunctions, RotationsAreOrthogonalAndNotTrivial) {
  for (const auto& name : ClassicBenchmarkNames()) {
    for (int dim : {2, 10, 30, 100}) {
      const std::vector<double> r = BenchmarkRotation(name, dim);
      const std::size_t n = static_cast<std::size_t>(dim);
      double worst = 0.0, largest = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
          double s = 0.0;
          for (std::size_t k = 0; k < n; ++k) s += r[k * n + i] * r[k * n + j];  // (R^T R)(i, j)
          worst = std::max(worst, std::abs(s - (i == j ? 1.0 : 0.0)));
          largest = std::max(largest, std::abs(r[i * n + j]));
        }
      }
      EXPECT_LE(worst, 1e-12) << name << " D=" << dim;
      // Not the identity nor a signed permutation: some entry is far from 0 and 1
      EXPECT_LT(largest, 1.0 - 1e-3) << name << " D=" << dim;
    }
  }
  // Two functions, two rotations; one function, the same rotation every time
  EXPECT_NE(BenchmarkRotation("sphere", 10), BenchmarkRotation("rastrigin", 10));
  EXPECT_EQ(BenchmarkRotation("sphere", 10), BenchmarkRotation("sphere", 10));
}

TEST(BenchmarkFunctions, ClassicFormulasMatchTheirTextbookForms) {
  // GIVEN z, the point x = o + R^T z (so R (x - o) = z up to rounding)
  const int dim = 10;
  const std::vector<double> z = {0.3, -1.2, 0.7, 2.1, -0.4, 0.05, 1.7, -2.5, 0.9, -0.6};
  const double pi = std::numbers::pi;
  const auto expect = [&](const char* name, double textbook) {
    const BenchmarkProblem p = MakeBenchmark(name, dim);
    const std::vector<double> x = PointOf(BenchmarkShift(name, dim), BenchmarkRotation(name, dim), z);
    EXPECT_TRUE(CompareNear(Value(p, x), textbook, 1e-10, 1e-12)) << name;
  };
  double sphere = 0, elliptic = 0, rosen = 0, rastrigin = 0, s2 = 0, sc = 0, gs = 0, gp = 1;
  for (int i = 0; i < dim; ++i) {
    sphere += z[i] * z[i];
    elliptic += std::pow(1e6, i / 9.0) * z[i] * z[i];
    rastrigin += z[i] * z[i] - 10.0 * std::cos(2 * pi * z[i]) + 10.0;
    s2 += z[i] * z[i];
    sc += std::cos(2 * pi * z[i]);
    gs += z[i] * z[i] / 4000.0;
    gp *= std::cos(z[i] / std::sqrt(i + 1.0));
  }
  for (int i = 0; i + 1 < dim; ++i) {  // Rosenbrock at y = z + 1
    const double y = z[i] + 1, y1 = z[i + 1] + 1;
    rosen += 100 * (y * y - y1) * (y * y - y1) + (y - 1) * (y - 1);
  }
  // Levy at x = z + 1: w = 1 + (x - 1) / 4
  std::vector<double> w(dim);
  for (int i = 0; i < dim; ++i) w[i] = 1 + z[i] / 4;
  double levy = std::pow(std::sin(pi * w[0]), 2);
  for (int i = 0; i + 1 < dim; ++i) levy += (w[i] - 1) * (w[i] - 1) * (1 + 10 * std::pow(std::sin(pi * w[i] + 1), 2));
  levy += (w[dim - 1] - 1) * (w[dim - 1] - 1) * (1 + std::pow(std::sin(2 * pi * w[dim - 1]), 2));
  expect("sphere", sphere);
  expect("elliptic", elliptic);
  expect("rosenbrock", rosen);
  expect("rastrigin", rastrigin);
  expect("ackley", -20 * std::exp(-0.2 * std::sqrt(s2 / dim)) - std::exp(sc / dim) + 20 + std::numbers::e);
  expect("griewank", gs - gp + 1);
  expect("levy", levy);
}

TEST(BenchmarkFunctions, Cec2014IsPagmosWithItsOptimumAtItsShift) {
  for (int dim : {10, 30}) {
    for (int id = 1; id <= 30; ++id) {
      // GIVEN CEC 2014 function id through the registry and pagmo's own shift o
      const std::string name = "cec14_f" + std::to_string(id);
      const BenchmarkProblem p = MakeBenchmark(name, dim);
      const pagmo::cec2014 ref(static_cast<unsigned>(id), static_cast<unsigned>(dim));
      const std::vector<double> o(ref.get_origin_shift().begin(), ref.get_origin_shift().begin() + dim);
      EXPECT_EQ(p.f_star, 100.0 * id);
      EXPECT_EQ(p.box.lower, std::vector<double>(dim, -100.0));
      EXPECT_EQ(p.box.upper, std::vector<double>(dim, 100.0));
      // THEN f(o) = f* = 100 id, and larger at random points
      EXPECT_TRUE(CompareNear(Value(p, o), p.f_star, 1e-12, 0.0)) << name << " D=" << dim;
      double norm = 0.0;
      for (double v : o) norm += v * v;
      EXPECT_GT(std::sqrt(norm), 10.0) << name;  // not at the origin (the box centre)
      for (const auto& x : SamplePoints(p.box, 20, 1000 + static_cast<std::uint64_t>(id))) {
        EXPECT_GT(Value(p, x), p.f_star) << name;
        EXPECT_EQ(Value(p, x), ref.fitness(x)[0]) << name;  // pagmo's value, untouched
      }
    }
  }
}

/// True when some step of +-`step` along one coordinate from x lowers f.
bool SomeStepDescends(const BenchmarkProblem& p, const std::vector<double>& x, double step) {
  const double f0 = Value(p, x);
  for (std::size_t d = 0; d < x.size(); ++d) {
    for (double s : {-step, step}) {
      std::vector<double> y = x;
      y[d] += s;
      if (Value(p, y) < f0) return true;
    }
  }
  return false;
}

TEST(BenchmarkFunctions, Cec2014CompositionsHaveALocalOptimumAtTheBoxCentre) {
  // The trap that keeps F23-F30 out of the default suite (optimize/optbench.h): at the box
  // centre every composition function is exactly 200 above its optimum and no small step
  // descends, so an optimiser pulled towards the origin ends there without searching.
  for (int dim : {10, 30}) {
    for (int id = 23; id <= 30; ++id) {
      const BenchmarkProblem p = MakeBenchmark("cec14_f" + std::to_string(id), dim);
      const std::vector<double> centre(static_cast<std::size_t>(dim), 0.0);
      EXPECT_TRUE(CompareNear(Value(p, centre) - p.f_star, 200.0, 1e-9, 0.0)) << id << " D=" << dim;
      EXPECT_FALSE(SomeStepDescends(p, centre, 0.05)) << id << " D=" << dim;
    }
  }
  // and a function of the suite has no such point there
  EXPECT_TRUE(SomeStepDescends(MakeBenchmark("cec14_f22", 10), std::vector<double>(10, 0.0), 0.05));
}

TEST(BenchmarkFunctions, ObjectivesGiveTheSameValuesFromSeveralThreads) {
  // GIVEN a CEC function (pagmo writes work vectors inside fitness) and a classic one
  for (const char* name : {"cec14_f23", "rastrigin"}) {
    const BenchmarkProblem p = MakeBenchmark(name, 30);
    const auto pts = SamplePoints(p.box, 400, 5);
    std::vector<double> serial;
    for (const auto& x : pts) serial.push_back(Value(p, x));
    // WHEN two threads evaluate them at once
    std::vector<double> a(pts.size()), b(pts.size());
    std::thread t1([&] {
      for (std::size_t i = 0; i < pts.size(); ++i) a[i] = Value(p, pts[i]);
    });
    std::thread t2([&] {
      for (std::size_t i = pts.size(); i-- > 0;) b[i] = Value(p, pts[i]);
    });
    t1.join();
    t2.join();
    // THEN each gets the serial values
    EXPECT_EQ(a, serial) << name;
    EXPECT_EQ(b, serial) << name;
  }
}

TEST(BenchmarkFunctions, UnknownNamesAndDimensionsAreRefusedNamingTheChoices) {
  try {
    MakeBenchmark("nope", 10);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("functions = \"nope\""), std::string::npos) << m;
    EXPECT_NE(m.find("rastrigin"), std::string::npos) << m;
    EXPECT_NE(m.find("cec14_f30"), std::string::npos) << m;
  }
  EXPECT_THROW(MakeBenchmark("sphere", 7), ConfigError);
  EXPECT_THROW(MakeBenchmark("cec14_f17", 2), ConfigError);  // hybrids are not defined at D = 2
  EXPECT_THROW(MakeBenchmark("cec14_f31", 10), ConfigError);
  EXPECT_THROW(MakeBenchmark("cec14_f01", 10), ConfigError);
  EXPECT_TRUE(BenchmarkDefinedAt("cec14_f16", 2));
  EXPECT_FALSE(BenchmarkDefinedAt("cec14_f29", 2));
  EXPECT_EQ(BenchmarkNames().size(), 37u);
}

}  // namespace
}  // namespace tricert::optimize
