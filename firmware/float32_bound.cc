#include "firmware/float32_bound.h"

#include <cmath>
#include <deque>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "firmware/float32_enclosure.h"

namespace tricert::firmware {
namespace {

namespace bn = boost::numeric;

/// The box as flat vectors of ends, in VisitInput order.
struct Box {
  std::vector<double> lo, hi;
  int depth{0};
  double volume{1.0};  // share of the whole box
};

std::vector<double> Flat(StepInput<double> in, std::vector<std::string>* names = nullptr) {
  std::vector<double> v;
  VisitInput(in, [&](const char* name, double& x) {
    v.push_back(x);
    if (names) names->push_back(name);
  });
  return v;
}

std::string Number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void Validate(const FlightParams& p, const std::vector<double>& lo, const std::vector<double>& hi,
              const std::vector<std::string>& names, const Float32BoundOptions& o) {
  if (p.law == FlightLaw::kBlf || p.law == FlightLaw::kPid) {
    controller::ValidateOrThrow(p.controller, "float32_bound.params.controller");
  } else {
    throw ConfigError("float32_bound.params.law = " +
                      std::to_string(static_cast<std::uint32_t>(p.law)) +
                      ": expected 0 (BLF) or 1 (PID)");
  }
  if (p.law == FlightLaw::kPid) {
    controller::ValidateOrThrow(p.pid, "float32_bound.params.pid", p.controller.gravity_m_s2);
  }
  if (p.allocate != 0) controller::ValidateOrThrow(p.allocation, "float32_bound.params.allocation");
  for (std::size_t i = 0; i < lo.size(); ++i) {
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]) || !(lo[i] <= hi[i])) {
      throw ConfigError("float32_bound.box." + names[i] + " = [" + Number(lo[i]) + ", " +
                        Number(hi[i]) + "]: expected finite ends with lo <= hi");
    }
  }
  if (o.max_depth < 0 || o.max_depth > 60) {
    throw ConfigError("float32_bound.max_depth = " + std::to_string(o.max_depth) +
                      ": expected a value in [0, 60]");
  }
  if (o.max_boxes < 1) {
    throw ConfigError("float32_bound.max_boxes = " + std::to_string(o.max_boxes) +
                      ": expected a value >= 1");
  }
}

/// One input of the enclosure step: real [lo, hi], err 0 (float inputs) or the rounding on
/// entry, [-u, u]|X| + [-eta, eta].
Float32Enclosure Input(double lo, double hi, bool round) {
  const Interval x(lo, hi);
  if (!round) return Float32Enclosure(x, Interval(0.0));
  const Interval r = Interval(Float32Enclosure::kUnitRoundoff) * Interval(bn::norm(x)) +
                     Interval(Float32Enclosure::kUnderflow);
  return Float32Enclosure(x, Interval(-r.upper(), r.upper()));
}

/// Restores the thread's flags of the enclosure type on exit (the analysis resets them per
/// box).
class FlagGuard {
 public:
  FlagGuard() : undecided_(Float32UndecidedFlag()), hazards_(Float32HazardFlags()) {}
  ~FlagGuard() {
    Float32UndecidedFlag() = undecided_;
    Float32HazardFlags() = hazards_;
  }
  FlagGuard(const FlagGuard&) = delete;
  FlagGuard& operator=(const FlagGuard&) = delete;

 private:
  bool undecided_;
  std::uint32_t hazards_;
};

}  // namespace

const Float32OutputBound& Float32BoundResult::Output(const std::string& name) const {
  for (const Float32OutputBound& o : outputs) {
    if (o.name == name) return o;
  }
  throw ConfigError("float32_bound output = \"" + name + "\": expected a name of VisitOutput");
}

Float32BoundResult Float32Bound(const FlightParams& params, const StepInput<double>& lo,
                                const StepInput<double>& hi, const Float32BoundOptions& options) {
  std::vector<std::string> names;
  const std::vector<double> lo_flat = Flat(lo, &names), hi_flat = Flat(hi);
  Validate(params, lo_flat, hi_flat, names, options);
  const FlagGuard guard;
  const FlightStep<Float32Enclosure> step(params);
  const std::size_t n = lo_flat.size();

  Float32BoundResult result;
  {
    StepOutput<Float32Enclosure> probe{};
    VisitOutput(
        probe,
        [&](const char* name, Float32Enclosure&) {
          result.outputs.push_back({name, Interval::empty(), Interval::empty()});
        },
        [](const char*, std::uint32_t&) {});
  }

  std::deque<Box> work;
  work.push_back({lo_flat, hi_flat, 0, 1.0});
  while (!work.empty()) {
    Box box = std::move(work.front());
    work.pop_front();
    StepInput<Float32Enclosure> in{};
    std::size_t k = 0;
    VisitInput(in, [&](const char*, Float32Enclosure& x) {
      x = Input(box.lo[k], box.hi[k], options.round_inputs);
      ++k;
    });
    Float32UndecidedFlag() = false;
    Float32HazardFlags() = 0;
    StepOutput<Float32Enclosure> out = step(in);
    ++result.boxes_evaluated;
    const bool undecided = Float32UndecidedFlag();
    const std::uint32_t hazards = Float32HazardFlags();
    result.deepest = std::max(result.deepest, box.depth);

    if (undecided || hazards != 0) {
      // Split at the widest coordinate relative to the whole box, if the limits allow.
      const bool room = box.depth < options.max_depth &&
                        result.boxes_evaluated + static_cast<int>(work.size()) + 2 <= options.max_boxes;
      std::size_t widest = n;
      double widest_share = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double whole = hi_flat[i] - lo_flat[i];
        if (!(whole > 0.0)) continue;
        const double share = (box.hi[i] - box.lo[i]) / whole;
        const double mid = 0.5 * box.lo[i] + 0.5 * box.hi[i];
        if (share > widest_share && box.lo[i] < mid && mid < box.hi[i]) {
          widest_share = share;
          widest = i;
        }
      }
      if (room && widest < n) {
        const double mid = 0.5 * box.lo[widest] + 0.5 * box.hi[widest];
        Box left = box, right = box;
        left.hi[widest] = mid;
        right.lo[widest] = mid;
        left.depth = right.depth = box.depth + 1;
        left.volume = right.volume = 0.5 * box.volume;
        work.push_back(std::move(left));
        work.push_back(std::move(right));
        continue;
      }
      if (undecided) {
        ++result.leaves_undecided;
        result.undecided_fraction += box.volume;
        continue;
      }
      ++result.leaves_hazard;
      result.hazard_fraction += box.volume;
      result.hazards |= hazards;
    }
    ++result.leaves_decided;
    result.status |= out.status;
    result.allocation_status |= out.allocation_status;
    std::size_t j = 0;
    VisitOutput(
        out,
        [&](const char*, Float32Enclosure& x) {
          Float32OutputBound& b = result.outputs[j++];
          b.real = bn::empty(b.real) ? x.real() : bn::hull(b.real, x.real());
          b.err = bn::empty(b.err) ? x.err() : bn::hull(b.err, x.err());
        },
        [](const char*, std::uint32_t&) {});
  }
  return result;
}

}  // namespace tricert::firmware
