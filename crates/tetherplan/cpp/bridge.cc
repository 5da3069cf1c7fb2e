// C++ side of the OMPL bridge: joint space, seeded sampling, the Rust validity checker,
// the planner table, planning and logging. The contract is documented in src/motion/ompl.rs.

#include "tetherplan/cpp/bridge.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateProjections.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl/geometric/planners/AnytimePathShortening.h>
#include <ompl/geometric/planners/cforest/CForest.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/ConnectionStrategy.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyLBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/rrt/pRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

#include "tetherplan/cpp/problem.h"
#include "tetherplan/src/motion/ompl.rs.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace tetherplan {
namespace detail {

// ---------------------------------------------------------------------------------------
// Seeds

// splitmix64: derives independent, well-mixed seeds from (query seed, stream index).
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The uniform sampler of a joint space, with its RNG reseeded for one query.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace *space, std::uint64_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

// OMPL's path simplifier, with its RNG (used by shortcutting) reseeded for one query.
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr &si, std::uint64_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

og::PathSimplifierPtr make_simplifier(const ob::SpaceInformationPtr &si, std::uint64_t seed) {
  return std::make_shared<SeededSimplifier>(si, seed);
}

// Shortens `path` as OMPL's PathSimplifier::simplify does (vertex reduction, collapsing close
// vertices, then rounds of shortcutting), until `stop` holds, but without its last step, a
// B-spline smoothing: that step costs more than all the others together (it checks ever
// finer subdivisions of the whole path), shortens little, and can leave the path touching
// an invalid region.
void shorten(og::PathSimplifier &simplifier, og::PathGeometric &path,
             const ob::PlannerTerminationCondition &stop) {
  bool more = !stop && simplifier.reduceVertices(path);
  if (!stop) simplifier.collapseCloseVertices(path);
  for (int round = 0; more && round < 5 && !stop; ++round) more = simplifier.reduceVertices(path);
  more = true;
  for (int round = 0; more && round < 5 && !stop; ++round) more = simplifier.shortcutPath(path);
}

// ---------------------------------------------------------------------------------------
// Joint space

// A real vector space whose default projection is the first (up to) two joints: a
// deterministic projection for KPIECE, ProjEST, SBL, PDST, STRIDE, ... (OMPL's own default
// for more than two dimensions is a random linear projection drawn from the global RNG).
class JointSpace : public ob::RealVectorStateSpace {
 public:
  explicit JointSpace(unsigned int dim) : ob::RealVectorStateSpace(dim) {}

  void registerProjections() override {
    std::vector<unsigned int> axes{0};
    if (getDimension() > 1) axes.push_back(1);
    registerDefaultProjection(std::make_shared<ob::RealVectorOrthogonalProjectionEvaluator>(this, axes));
  }
};

std::shared_ptr<JointSpace> make_space(rust::Slice<const double> lower, rust::Slice<const double> upper) {
  auto space = std::make_shared<JointSpace>(static_cast<unsigned int>(lower.size()));
  ob::RealVectorBounds bounds(static_cast<unsigned int>(lower.size()));
  for (std::size_t i = 0; i < lower.size(); ++i) {
    bounds.setLow(static_cast<unsigned int>(i), lower[i]);
    bounds.setHigh(static_cast<unsigned int>(i), upper[i]);
  }
  space->setBounds(bounds);
  return space;
}

void copy_in(const rust::Slice<const double> &values, std::size_t offset, std::size_t dim, ob::State *state) {
  auto *out = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (std::size_t i = 0; i < dim; ++i) out[i] = values[offset + i];
}

// ---------------------------------------------------------------------------------------
// Validity checker

// Forwards every check to the Rust checker behind `handle`. Rust catches panics, so the
// callback never unwinds into OMPL; thread safety is the Rust handle's (it is Sync).
class RustChecker : public ob::StateValidityChecker {
 public:
  RustChecker(const ob::SpaceInformationPtr &si, const CheckerHandle &handle)
      : ob::StateValidityChecker(si), handle_(handle), dim_(si->getStateDimension()) {}

  bool isValid(const ob::State *state) const override {
    const double *q = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return checker_is_valid(handle_, rust::Slice<const double>(q, dim_));
  }

 private:
  const CheckerHandle &handle_;
  std::size_t dim_;
};

// ---------------------------------------------------------------------------------------
// Planners with a fix for OMPL 1.5.2

// BiTRRT tries to join its two trees only when they come within `connectionRange_` of each
// other, fixed by OMPL at 10 longest valid segments: with the fine resolutions the certifier
// asks for (0.5° of joint step, about 0.09 rad here) trees in a 6-D joint space practically
// never come that close, and BiTRRT solves nothing. This one declares `connection_range`;
// 0 (the default) means the planner's range, or OMPL's own value if that is larger.
class JointBiTRRT : public og::BiTRRT {
 public:
  explicit JointBiTRRT(const ob::SpaceInformationPtr &si) : og::BiTRRT(si) {
    declareParam<double>("connection_range", this, &JointBiTRRT::setConnectionRange,
                         &JointBiTRRT::getConnectionRange, "0.:1.:10000.");
  }

  void setup() override {
    og::BiTRRT::setup();  // sets the range (when 0) and OMPL's connection range
    connectionRange_ = connection_range_ > 0.0 ? connection_range_ : std::max(connectionRange_, getRange());
  }

  void setConnectionRange(double range) {
    connection_range_ = range;
    if (isSetup()) setup();
  }

  double getConnectionRange() const { return connection_range_; }

 private:
  double connection_range_{0.0};
};

// LazyPRM builds its connection strategy (k nearest neighbours within the range) as soon as
// `range` or `max_nearest_neighbors` is set, with the range of that moment: a `range` of 0
// (OMPL picks it in setup()), or `max_nearest_neighbors` before `range`, leaves a roadmap
// bounded at distance 0, without a single edge. This one builds the strategy in setup(),
// once the range is known (OMPL's setRange() calls setup() again once set up).
class JointLazyPRM : public og::LazyPRM {
 public:
  explicit JointLazyPRM(const ob::SpaceInformationPtr &si) : og::LazyPRM(si) {
    declareParam<unsigned int>("max_nearest_neighbors", this, &JointLazyPRM::setNeighbors,
                               &JointLazyPRM::getNeighbors, "8:1000");
  }

  // OMPL's LazyPRM adds one goal state of a goal set per solve() call: this one adds all
  // (valid ones) first, so that a first goal the roadmap cannot reach does not end the query.
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition &ptc) override {
    checkValidity();
    const auto *goal = dynamic_cast<const ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal != nullptr)
      while (goalM_.size() < goal->maxSampleCount()) {
        const ob::State *state = pis_.nextGoal();
        if (state == nullptr) break;
        goalM_.push_back(addMilestone(si_->cloneState(state)));
      }
    return og::LazyPRM::solve(ptc);
  }

  void setup() override {
    og::LazyPRM::setup();  // sets the range when 0, and the nearest neighbours structure
    setConnectionStrategy(og::KBoundedStrategy<Vertex>(neighbors_, getRange(), nn_));
  }

  void setNeighbors(unsigned int k) {
    neighbors_ = k;
    if (isSetup()) setup();
  }

  unsigned int getNeighbors() const { return neighbors_; }

 private:
  unsigned int neighbors_{5};  // OMPL's default for LazyPRM (magic::DEFAULT_NEAREST_NEIGHBORS_LAZY)
};

// ---------------------------------------------------------------------------------------
// Planner table (OMPL 1.5 has no factory; MoveIt keeps a similar name -> allocator table)

using Allocator = ob::PlannerPtr (*)(const ob::SpaceInformationPtr &);

template <class P>
ob::PlannerPtr allocate(const ob::SpaceInformationPtr &si) {
  return std::make_shared<P>(si);
}

// Every OMPL 1.5 geometric planner that needs nothing but a SpaceInformation and solves a
// goal set exactly. Left out: TSRRT (task space), VFRRT (vector field), XXL (decomposition),
// QRRT (quotient spaces), Lightning/Thunder (experience databases), pSBL (accepts a single
// GoalState only, not GoalStates), SST (its random-length propagation never lands exactly
// on a goal state, so it only finds approximate solutions to a goal set). BiTRRT and LazyPRM
// are the fixed ones above.
const std::vector<std::pair<std::string, Allocator>> &planner_table() {
  static const std::vector<std::pair<std::string, Allocator>> table{
      {"RRTConnect", &allocate<og::RRTConnect>},
      {"RRT", &allocate<og::RRT>},
      {"RRTstar", &allocate<og::RRTstar>},
      {"RRTsharp", &allocate<og::RRTsharp>},
      {"RRTXstatic", &allocate<og::RRTXstatic>},
      {"InformedRRTstar", &allocate<og::InformedRRTstar>},
      {"SORRTstar", &allocate<og::SORRTstar>},
      {"BiTRRT", &allocate<JointBiTRRT>},
      {"TRRT", &allocate<og::TRRT>},
      {"LBTRRT", &allocate<og::LBTRRT>},
      {"LazyLBTRRT", &allocate<og::LazyLBTRRT>},
      {"LazyRRT", &allocate<og::LazyRRT>},
      {"pRRT", &allocate<og::pRRT>},
      {"BITstar", &allocate<og::BITstar>},
      {"ABITstar", &allocate<og::ABITstar>},
      {"AITstar", &allocate<og::AITstar>},
      {"PRM", &allocate<og::PRM>},
      {"PRMstar", &allocate<og::PRMstar>},
      {"LazyPRM", &allocate<JointLazyPRM>},
      {"LazyPRMstar", &allocate<og::LazyPRMstar>},
      {"SPARS", &allocate<og::SPARS>},
      {"SPARStwo", &allocate<og::SPARStwo>},
      {"KPIECE1", &allocate<og::KPIECE1>},
      {"BKPIECE1", &allocate<og::BKPIECE1>},
      {"LBKPIECE1", &allocate<og::LBKPIECE1>},
      {"EST", &allocate<og::EST>},
      {"BiEST", &allocate<og::BiEST>},
      {"ProjEST", &allocate<og::ProjEST>},
      {"SBL", &allocate<og::SBL>},
      {"STRIDE", &allocate<og::STRIDE>},
      {"PDST", &allocate<og::PDST>},
      {"FMT", &allocate<og::FMT>},
      {"BFMT", &allocate<og::BFMT>},
      {"RLRT", &allocate<og::RLRT>},
      {"BiRLRT", &allocate<og::BiRLRT>},
      {"CForest", &allocate<og::CForest>},
      {"AnytimePathShortening", &allocate<og::AnytimePathShortening>},
  };
  return table;
}

ob::PlannerPtr allocate_planner(const std::string &name, const ob::SpaceInformationPtr &si) {
  for (const auto &entry : planner_table())
    if (entry.first == name) return entry.second(si);
  throw std::invalid_argument("unknown planner `" + name + "`");
}

std::size_t set_params(ob::Planner &planner, rust::Slice<const Param> params) {
  for (std::size_t i = 0; i < params.size(); ++i) {
    bool accepted = false;
    try {
      accepted = planner.params().setParam(std::string(params[i].key), std::string(params[i].value));
    } catch (const std::exception &) {
      // OMPL 1.5 lets the number parser's std::runtime_error escape for malformed values.
    }
    if (!accepted) return i;
  }
  return params.size();
}

// ---------------------------------------------------------------------------------------
// Space information and problem definition

ob::SpaceInformationPtr make_space_information(const CheckerHandle &checker, rust::Slice<const double> lower,
                                               rust::Slice<const double> upper, std::uint64_t seed,
                                               double resolution) {
  auto space = make_space(lower, upper);
  auto samplers = std::make_shared<std::atomic<std::uint64_t>>(0);
  space->setStateSamplerAllocator([seed, samplers](const ob::StateSpace *s) -> ob::StateSamplerPtr {
    // Each sampler of the query (PRM has two, pRRT one per thread, a benchmark one per run
    // and planner) gets its own stream.
    return std::make_shared<SeededSampler>(s, mix_seed(seed, 1 + samplers->fetch_add(1)));
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<RustChecker>(si, checker));
  si->setStateValidityCheckingResolution(resolution);
  si->setup();
  return si;
}

void set_problem(ob::ProblemDefinition &pdef, rust::Slice<const double> start, rust::Slice<const double> goals,
                 bool stop_at_first_solution) {
  const auto &si = pdef.getSpaceInformation();
  const std::size_t dim = start.size();
  ob::ScopedState<> start_state(si->getStateSpace());
  copy_in(start, 0, dim, start_state.get());
  pdef.addStartState(start_state);
  auto goal = std::make_shared<ob::GoalStates>(si);
  ob::ScopedState<> goal_state(si->getStateSpace());
  for (std::size_t offset = 0; offset < goals.size(); offset += dim) {
    copy_in(goals, offset, dim, goal_state.get());
    goal->addState(goal_state);
  }
  pdef.setGoal(goal);
  if (stop_at_first_solution) {
    // Optimizing planners (RRTstar, PRMstar, CForest, ...) keep their solution to themselves
    // until they stop; an objective that any path satisfies makes them stop at the first one.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(objective->infiniteCost());
    pdef.setOptimizationObjective(objective);
  }
}

}  // namespace detail

namespace {

// ---------------------------------------------------------------------------------------
// Logging

class TracingOutputHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string &text, ompl::msg::LogLevel level, const char *filename, int line) override {
    std::uint8_t severity = 0;  // debug (and OMPL's developer levels)
    if (level == ompl::msg::LOG_INFO) severity = 1;
    if (level == ompl::msg::LOG_WARN) severity = 2;
    if (level >= ompl::msg::LOG_ERROR) severity = 3;
    const std::string file = filename != nullptr ? filename : "";
    ompl_log(severity, bytes(text), bytes(file), line);
  }

 private:
  static rust::Slice<const std::uint8_t> bytes(const std::string &s) {
    return rust::Slice<const std::uint8_t>(reinterpret_cast<const std::uint8_t *>(s.data()), s.size());
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------
// Bridge functions

void install_log_handler() {
  static TracingOutputHandler handler;  // OMPL keeps the raw pointer: it must live forever
  ompl::msg::useOutputHandler(&handler);
  ompl::msg::setLogLevel(ompl::msg::LOG_DEBUG);  // tracing's subscriber does the filtering
}

void init_process(std::uint64_t seed) {
  auto global = static_cast<std::uint32_t>(detail::mix_seed(seed, 0));
  ompl::RNG::setSeed(global == 0 ? 1 : global);  // OMPL ignores a zero seed
}

rust::Vec<rust::String> planner_names() {
  rust::Vec<rust::String> names;
  for (const auto &entry : detail::planner_table()) names.push_back(rust::String(entry.first));
  return names;
}

rust::Vec<rust::String> planner_params(rust::Str name) {
  auto space = std::make_shared<detail::JointSpace>(2);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto planner = detail::allocate_planner(std::string(name), si);
  std::vector<std::string> keys;
  planner->params().getParamNames(keys);
  rust::Vec<rust::String> out;
  for (const auto &key : keys) out.push_back(rust::String(key));
  return out;
}

PlanOutcome plan(const CheckerHandle &checker, const PlanRequest &request) {
  using namespace detail;
  const std::size_t dim = request.lower.size();
  PlanOutcome outcome{false, rust::String(), 0.0, rust::Vec<double>(), false, 0};

  const std::uint64_t seed = request.seed;
  auto si = make_space_information(checker, request.lower, request.upper, seed, request.resolution);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  set_problem(*pdef, request.start, request.goals, request.stop_at_first_solution);

  auto planner = allocate_planner(std::string(request.planner), si);
  planner->setProblemDefinition(pdef);
  const std::size_t rejected = set_params(*planner, request.params);
  if (rejected < request.params.size()) {
    outcome.rejected_param = true;
    outcome.rejected_index = rejected;
    return outcome;
  }
  planner->setup();

  // Time limit, cancellation and checker panics, all decided on the Rust side (the same test
  // makes the checker answer "invalid" at once when it holds, see src/motion/ompl.rs): it
  // covers solving and simplifying.
  const ob::PlannerTerminationCondition stop([&checker] { return checker_should_stop(checker); });
  ob::PlannerTerminationCondition ptc = stop;
  if (request.stop_at_first_solution)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(pdef));
  // The condition's conversion to a PTC captures `this`: it must outlive the solve.
  ob::IterationTerminationCondition iterations(request.max_iterations);
  if (request.max_iterations > 0)
    ptc = ob::plannerOrTerminationCondition(ptc, iterations);

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = planner->solve(ptc);
  outcome.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  outcome.status = rust::String(status.asString());
  // A panic or a cancellation is reported by the Rust side, whatever this returns.
  if (!pdef->hasExactSolution()) return outcome;

  const og::PathGeometric solution(*pdef->getSolutionPath()->as<og::PathGeometric>());
  og::PathGeometric path(solution);
  if (request.simplify) {
    SeededSimplifier simplifier(si, mix_seed(seed, 0));
    // The remaining time only; not even one round once it is over.
    shorten(simplifier, path, stop);
    // Should the shortened path fail OMPL's own check, keep the planner's checked path.
    // After the deadline every check fails, which also keeps the planner's path.
    if (!path.check()) path = solution;
  }
  for (const ob::State *state : path.getStates()) {
    const double *q = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < dim; ++i) outcome.states.push_back(q[i]);
  }
  outcome.solved = true;
  return outcome;
}

}  // namespace tetherplan
