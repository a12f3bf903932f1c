#pragma once
/// @file
/// The rigorous float32 error bound of the flight step over an input box (issue 13 items 2
/// and 3: "the float32 error of v_phi over the operating box", which the channel's Lyapunov
/// proof takes as a bounded input disturbance). Host side.
///
/// The step (firmware/flight_step.h) runs on firmware::Float32Enclosure over the box. Where
/// a comparison of the step is undecided over a box (the real controller or the chip may
/// branch either way, or the two differently) or a float32 hazard is raised (overflow or
/// NaN, possibly from the overestimation of a wide box), the box is bisected at the middle
/// of its widest coordinate (relative to the coordinate's width in the whole box, so the
/// choice does not depend on units) and both halves are evaluated, breadth first, up to
/// `max_depth` bisections of one box and `max_boxes` evaluations in all. Boxes still
/// undecided at the limit are reported by their share of the volume and their outputs are
/// left out of the bound (they are guesses). Leaves with a hazard still at the limits enter
/// the bound (the outputs that depend on the overflowing or NaN value then have the whole
/// line as their error: the chip may compute inf or NaN there) and are reported by their
/// volume share and hazard bits. The bound of each output is the hull, over the decided
/// leaves, of the error enclosures: for every input of those leaves the float32
/// output minus the real one lies in it.

#include <cstdint>
#include <string>
#include <vector>

#include "common/interval.h"
#include "firmware/flight_step.h"

namespace tricert::firmware {

/// Limits and input model of the analysis.
struct Float32BoundOptions {
  /// Bisections of one box at most, in [0, 60] (a leaf then has 2^-depth of the volume).
  int max_depth{16};
  /// Step evaluations at most (each box evaluated once), >= 1.
  int max_boxes{4096};
  /// false: the box's values are the chip's float inputs exactly (inputs err = 0; a box
  /// between floats stands for the floats in it). true: the inputs are real values rounded
  /// to nearest float on entry (err = [-u, u]|X| + [-2^-150, 2^-150]), the sensors'
  /// quantisation to float counted as part of the float32 error.
  bool round_inputs{false};
};

/// One output field of the step over the decided part of the box.
struct Float32OutputBound {
  std::string name;  ///< VisitOutput's name ("Mx", "v_phi", ...)
  Interval real;     ///< enclosure of the real output (empty when nothing was decided)
  Interval err;      ///< enclosure of float32 minus real (empty when nothing was decided)
};

/// The result of Float32Bound.
struct Float32BoundResult {
  std::vector<Float32OutputBound> outputs;  ///< in VisitOutput order
  /// Volume share of the box whose leaves stayed undecided at the limits, in [0, 1].
  double undecided_fraction{0.0};
  /// Volume share of the decided leaves with a float32 hazard, in [0, 1].
  double hazard_fraction{0.0};
  /// Union of the Float32Hazard bits of those leaves (0: no overflow or NaN possible in
  /// the decided part).
  std::uint32_t hazards{0};
  /// Union of the status and allocation-status words of the decided leaves.
  std::uint32_t status{0};
  std::uint32_t allocation_status{0};
  int boxes_evaluated{0};   ///< step evaluations
  int leaves_decided{0};    ///< leaves that entered the bound (hazard leaves included)
  int leaves_undecided{0};  ///< leaves left undecided
  int leaves_hazard{0};     ///< decided leaves with a hazard
  int deepest{0};           ///< largest bisection depth reached
  /// The bound of the output called `name`; throws ConfigError for an unknown name.
  const Float32OutputBound& Output(const std::string& name) const;
};

/// The float32 error of every output of the step over the box [lo, hi] (componentwise).
/// @throws ConfigError naming the field when lo > hi or an end is not finite, when the
///         options are out of range, or when FlightStep's configs fail ValidateOrThrow.
/// Leaves the thread's undecided and hazard flags of Float32Enclosure as they were.
Float32BoundResult Float32Bound(const FlightParams& params, const StepInput<double>& lo,
                                const StepInput<double>& hi, const Float32BoundOptions& options = {});

}  // namespace tricert::firmware
