// Internal to the C++ side of the bridge: the pieces that plan() (cpp/bridge.cc) and
// benchmark() (cpp/benchmark.cc) share. Include after "tetherplan/src/motion/ompl.rs.h".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathSimplifier.h>

#include "rust/cxx.h"

namespace tetherplan {

struct CheckerHandle;
struct Param;

namespace detail {

// splitmix64: derives independent, well-mixed seeds from (seed, stream index).
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

// The joint space (box bounds, seeded samplers: one stream of `seed` per sampler allocated)
// with the Rust checker behind `checker`, set up.
ompl::base::SpaceInformationPtr make_space_information(const CheckerHandle &checker, rust::Slice<const double> lower,
                                                       rust::Slice<const double> upper, std::uint64_t seed,
                                                       double resolution);

// Adds the start, the goal set (row by row) and, when `stop_at_first_solution`, an objective
// that any path satisfies, to `pdef`.
void set_problem(ompl::base::ProblemDefinition &pdef, rust::Slice<const double> start,
                 rust::Slice<const double> goals, bool stop_at_first_solution);

// OMPL's path simplifier (without a goal: it shortens, it does not look for other goals),
// with its generator seeded from `seed`.
ompl::geometric::PathSimplifierPtr make_simplifier(const ompl::base::SpaceInformationPtr &si, std::uint64_t seed);

// A planner of the planner table by name (throws std::invalid_argument for an unknown one).
ompl::base::PlannerPtr allocate_planner(const std::string &name, const ompl::base::SpaceInformationPtr &si);

// Sets `params` in order; the index of the first one the planner refuses, or params.size().
std::size_t set_params(ompl::base::Planner &planner, rust::Slice<const Param> params);

}  // namespace detail
}  // namespace tetherplan
