// Internal to the C++ side of the bridge: the pieces that plan() and the planner sessions
// (cpp/bridge.cc) and benchmark() (cpp/benchmark.cc) share. Include after
// "tetherplan/src/motion/ompl.rs.h".
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/geometric/PathSimplifier.h>

#include "rust/cxx.h"

namespace tetherplan {

struct CheckerHandle;
struct Param;

namespace detail {

// splitmix64: derives independent, well-mixed seeds from (seed, stream index).
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

// The Rust checker that a space information's validity checker and motion validator call:
// the handle of one query at a time (null between queries: every state is then invalid).
struct CheckerSlot {
  const CheckerHandle *handle = nullptr;
};

class SeededSampler;

// The state samplers of a space and their seeds: the k-th sampler allocated for a query
// (k = 1, 2, ...) draws from stream k of the query's seed. A planner that keeps its sampler
// across queries (LazyPRM allocates it in setup()) gets it reseeded by restart(), in
// allocation order, so a query gives the samples of a fresh set-up. A sampler that no
// planner holds any more is handed out again, reseeded, instead of a new one (a new one
// costs a generator drawn from OMPL's global seed sequence). Thread safe (PRM and pRRT
// allocate samplers from several threads).
class SamplerSeeds {
 public:
  explicit SamplerSeeds(std::uint64_t seed) : seed_(seed) {}

  // Starts a query with `seed`: reseeds the samplers in use, streams 1, 2, ...
  void restart(std::uint64_t seed);

  // A sampler of `space` (the space of every sampler of this object) on the next stream.
  ompl::base::StateSamplerPtr allocate(const ompl::base::StateSpace *space);

 private:
  std::mutex mutex_;
  std::uint64_t seed_;
  std::uint64_t allocated_ = 0;
  // Every sampler made, in allocation order; in use while someone else holds it too.
  std::vector<std::shared_ptr<SeededSampler>> samplers_;
};

// The joint space (box bounds, samplers seeded by `seeds`) with the Rust checker behind
// `checker` as validity checker and the batched motion validator, set up.
ompl::base::SpaceInformationPtr make_space_information(const std::shared_ptr<const CheckerSlot> &checker,
                                                       rust::Slice<const double> lower,
                                                       rust::Slice<const double> upper,
                                                       const std::shared_ptr<SamplerSeeds> &seeds,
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
