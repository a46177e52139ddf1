// FluidRun's solver (private to sim/fluid_*.cpp): the SphFluid of the scene's kernel.
#pragma once
#include <utility>
#include <variant>

#include "kernels/kernels.hpp"
#include "sim/fluid_run.hpp"
#include "sph/fluid.hpp"

namespace sphlub {

struct FluidRun::Solver {
  std::variant<SphFluid<QuinticSpline>, SphFluid<WendlandC2>> f;
  template <class... A>
  explicit Solver(A&&... a) : f(std::forward<A>(a)...) {}
  template <class Fn>
  auto visit(Fn&& fn) {
    return std::visit(std::forward<Fn>(fn), f);
  }
};

}  // namespace sphlub
