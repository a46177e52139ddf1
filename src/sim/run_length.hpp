// The number of steps of a run, checked before it becomes an integer: a run length or a time
// step at the edge of the double range (strain_per_step = 1e-34, strain = 1e300) must be an
// input error naming its keys, not an overflowed step count that runs 0 steps and exits 0.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace sphlub {

// The most steps a run may take (the range of run.steps).
inline constexpr double kMaxRunSteps = 1e12;

// ceil(x - slack) as a step count; `keys` names what set x (e.g. "run.strain /
// integrator.strain_per_step").
inline long checked_step_count(double x, const std::string& file, const std::string& key,
                               const std::string& keys, double slack = 1e-9) {
  const double n = std::ceil(x - slack);
  if (!std::isfinite(n) || n > kMaxRunSteps) {
    throw InputError(file, key,
                     fmt::format("the run would take {} steps ({}); at most {:g} are allowed: "
                                 "shorten the run or lengthen the time step",
                                 std::isfinite(n) ? fmt::format("{:.6g}", n) : "infinitely many",
                                 keys, kMaxRunSteps));
  }
  return n < 0.0 ? 0L : static_cast<long>(n);
}

}  // namespace sphlub
