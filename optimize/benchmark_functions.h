#pragma once
/// @file
/// The test functions an optimiser is judged on (doc 03 "How the optimiser is judged",
/// issue 15): never with the optimum at the origin or at the centre of the box.
///
/// Two families, one registry (name -> objective, box, optimum f*):
///  - the classic functions shifted AND rotated, f(x) = g(R (x - o)) + bias, where g has its
///    global minimum g(0) = 0 (Rosenbrock and Levy are written about their optimum, as
///    CEC 2014 writes Rosenbrock), o is a fixed pseudo-random point of
///    centre + [-0.8, 0.8] (half width) drawn from common/rng.h's CounterRng with a fixed seed
///    per function (the stream names the dimension), and R a fixed random orthogonal matrix
///    (Householder QR of a CounterRng standard-normal matrix, its columns' signs fixed by
///    diag(R) > 0: Haar-distributed). The optimum is x* = o, f* = bias = 0; f(o) = 0 exactly
///    (R 0 = 0 and every g is written so that g(0) rounds to 0);
///  - the CEC 2014 suite (Liang, Qu, Suganthan, "Problem definitions and evaluation criteria
///    for the CEC 2014 special session", Tech. Rep. 201311, Zhengzhou University and NTU,
///    2013) through pagmo2's `pagmo::cec2014` (Debian libpagmo-dev 2.18): its shift vectors,
///    rotation matrices and shuffles are compiled into libpagmo (src/problems/
///    cec2014_data.hpp), nothing is read from disk. Box [-100, 100]^D, f* = 100 N for
///    function N, dimensions 2, 10, 20, 30, 50, 100 (hybrids and compositions 17-22, 29, 30
///    not at 2). A trap measured in that data: every composition function F23-F30 has
///    f(0) - f* = 200 exactly, a local optimum at the box centre, so an optimiser pulled
///    towards the origin (AO, IAO, GWO: doc 03) reaches error 200 without searching; the
///    benchmark's default suite leaves them out (optimize/optbench.h).
///
/// Every objective is safe to call from several threads at once: the classic ones read only
/// constant data, and pagmo::cec2014 (whose fitness writes mutable work vectors) is kept one
/// instance per thread.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "optimize/optimizer.h"

namespace tricert::optimize {

/// One benchmark problem at one dimension.
struct BenchmarkProblem {
  std::string name;         ///< registry name: "rastrigin", "cec14_f9"
  std::string description;  ///< what it is, for the reports: "shifted rotated Rastrigin"
  int dim{0};
  Box box;
  double f_star{0};         ///< the global minimum
  Objective objective;      ///< thread-safe (see the file comment)
};

/// The dimensions every function of the registry is defined at (pagmo::cec2014's list; the
/// hybrid and composition functions of CEC 2014 exclude 2).
inline constexpr int kBenchmarkDims[] = {2, 10, 20, 30, 50, 100};

/// Every registry name: the seven classic functions (sphere, elliptic, rosenbrock,
/// rastrigin, ackley, griewank, levy), then cec14_f1 ... cec14_f30.
const std::vector<std::string>& BenchmarkNames();
/// The classic shifted rotated functions only.
const std::vector<std::string>& ClassicBenchmarkNames();
/// The CEC 2014 functions only.
const std::vector<std::string>& Cec2014BenchmarkNames();
bool IsBenchmarkName(std::string_view name);
/// True when `name` is defined at `dim` (a registry name at a dimension of kBenchmarkDims,
/// CEC 2014's 17-22, 29 and 30 not at 2).
bool BenchmarkDefinedAt(std::string_view name, int dim);

/// The problem `name` at `dim`. Throws ConfigError naming `field` ("functions") and listing
/// the registry when the name is unknown, or naming "dims" when it is not defined at dim.
BenchmarkProblem MakeBenchmark(std::string_view name, int dim, std::string_view field = "functions");

/// The shift o of classic function `name` at `dim` (x* = o).
std::vector<double> BenchmarkShift(std::string_view name, int dim);
/// The rotation R of classic function `name` at `dim`, row-major D x D.
std::vector<double> BenchmarkRotation(std::string_view name, int dim);
/// A random orthogonal D x D matrix, row-major: the Q of the Householder QR of the
/// standard-normal matrix A(i, j) = CounterRng(seed, stream).Normal(i D + j), with the
/// columns' signs chosen so that diag(R) > 0 (then Q is Haar-distributed, Mezzadri 2007).
std::vector<double> RandomRotation(int dim, std::uint64_t seed, std::uint64_t stream);

}  // namespace tricert::optimize
