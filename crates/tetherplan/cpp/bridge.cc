// C++ side of the OMPL bridge: joint space, seeded sampling, the Rust validity checker,
// the planner table, planning and logging. The contract is documented in src/motion/ompl.rs.

#include "tetherplan/cpp/bridge.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/MotionValidator.h>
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

// The uniform sampler of a joint space, with its RNG seeded for one query.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace *space, std::uint64_t seed) : ob::RealVectorStateSampler(space) { reseed(seed); }

  void reseed(std::uint64_t seed) { rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed)); }
};

void SamplerSeeds::restart(std::uint64_t seed) {
  std::lock_guard<std::mutex> lock(mutex_);
  seed_ = seed;
  allocated_ = 0;
  for (const auto &sampler : samplers_)
    if (sampler.use_count() > 1) sampler->reseed(mix_seed(seed_, 1 + allocated_++));
}

ob::StateSamplerPtr SamplerSeeds::allocate(const ob::StateSpace *space) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t stream = 1 + allocated_++;
  // Only this object holds a free sampler, and only under the lock can it be handed out.
  for (const auto &sampler : samplers_)
    if (sampler.use_count() == 1) {
      sampler->reseed(mix_seed(seed_, stream));
      return sampler;
    }
  samplers_.push_back(std::make_shared<SeededSampler>(space, mix_seed(seed_, stream)));
  return samplers_.back();
}

// OMPL's path simplifier, with its RNG (used by shortcutting) seeded for one query.
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr &si, std::uint64_t seed) : og::PathSimplifier(si) { reseed(seed); }

  void reseed(std::uint64_t seed) { rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed)); }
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

// Forwards every check to the Rust checker of the query (see CheckerSlot). Rust catches
// panics, so the callback never unwinds into OMPL; thread safety is the Rust handle's (it is
// Sync).
class RustChecker : public ob::StateValidityChecker {
 public:
  RustChecker(ob::SpaceInformation *si, std::shared_ptr<const CheckerSlot> slot)
      : ob::StateValidityChecker(si), slot_(std::move(slot)), dim_(si->getStateDimension()) {}

  bool isValid(const ob::State *state) const override {
    if (slot_->handle == nullptr) return false;
    const double *q = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return checker_is_valid(*slot_->handle, rust::Slice<const double>(q, dim_));
  }

 private:
  std::shared_ptr<const CheckerSlot> slot_;
  std::size_t dim_;
};

// The states one batch of a motion check holds: the 4 lanes that a SIMD checker (ArmChecker)
// checks at once. A larger batch checks more states past the first invalid one for no more
// throughput; a smaller one leaves lanes idle. A batch costs one call across the bridge.
constexpr std::size_t kBatch = 4;

// OMPL's motion validator with the checks in batches (the Rust checker's check_batch). It
// checks exactly the states that OMPL's DiscreteMotionValidator checks (the end state, and
// the interior states at j/n of the way, n = validSegmentCount, by the space's interpolate)
// and gives the same verdicts, the same last valid fraction and the same counts:
//   - checkMotion(s1, s2): the end state, then the interior states in DiscreteMotionValidator's
//     bisection order (coarse to fine), kBatch at a time; it stops after the first batch with
//     an invalid state;
//   - checkMotion(s1, s2, lastValid): the interior states in order, then the end state, kBatch
//     at a time; the first invalid state gives the last valid fraction.
class BatchMotionValidator : public ob::MotionValidator {
 public:
  BatchMotionValidator(ob::SpaceInformation *si, std::shared_ptr<const CheckerSlot> slot)
      : ob::MotionValidator(si), slot_(std::move(slot)), space_(si->getStateSpace().get()),
        dim_(si->getStateDimension()) {}

  bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
    const int nd = static_cast<int>(space_->validSegmentCount(s1, s2));
    Batch batch(*this);
    batch.add(s2);
    // DiscreteMotionValidator's queue of intervals [first, last] of interior states: each
    // one checks its middle state, then queues its two halves.
    std::vector<std::pair<int, int>> queue;
    if (nd >= 2) queue.emplace_back(1, nd - 1);
    ob::State *test = si_->allocState();
    bool result = true;
    std::size_t head = 0;
    while (result) {
      while (head < queue.size() && !batch.full()) {
        const std::pair<int, int> x = queue[head++];
        const int mid = (x.first + x.second) / 2;
        space_->interpolate(s1, s2, static_cast<double>(mid) / static_cast<double>(nd), test);
        batch.add(test);
        if (x.first < mid) queue.emplace_back(x.first, mid - 1);
        if (x.second > mid) queue.emplace_back(mid + 1, x.second);
      }
      if (batch.empty()) break;
      result = batch.first_invalid() == batch.size();
      batch.clear();
    }
    si_->freeState(test);
    count(result);
    return result;
  }

  bool checkMotion(const ob::State *s1, const ob::State *s2, std::pair<ob::State *, double> &lastValid) const override {
    const int nd = static_cast<int>(space_->validSegmentCount(s1, s2));
    // State j of the motion: interior states j = 1 .. nd - 1, then the end state as j = nd,
    // whose failure gives DiscreteMotionValidator's last valid fraction (nd - 1) / nd.
    Batch batch(*this);
    ob::State *test = si_->allocState();
    bool result = true;
    int failed = 0;
    int first = 1;  // j of the batch's first state
    for (int j = 1; result && j <= std::max(nd, 1); ++j) {
      if (j < nd) {
        space_->interpolate(s1, s2, static_cast<double>(j) / static_cast<double>(nd), test);
        batch.add(test);
      } else {
        batch.add(s2);
      }
      if (batch.full() || j >= nd) {
        const std::size_t k = batch.first_invalid();
        if (k < batch.size()) {
          result = false;
          failed = j >= nd && k + 1 == batch.size() ? nd : first + static_cast<int>(k);
        }
        first = j + 1;
        batch.clear();
      }
    }
    si_->freeState(test);
    if (!result) {
      lastValid.second = static_cast<double>(failed - 1) / static_cast<double>(nd);
      if (lastValid.first != nullptr) space_->interpolate(s1, s2, lastValid.second, lastValid.first);
    }
    count(result);
    return result;
  }

 private:
  // States to check together, row by row.
  class Batch {
   public:
    explicit Batch(const BatchMotionValidator &validator) : validator_(validator) {
      values_.reserve(kBatch * validator.dim_);
    }
    void add(const ob::State *state) {
      const double *q = state->as<ob::RealVectorStateSpace::StateType>()->values;
      values_.insert(values_.end(), q, q + validator_.dim_);
    }
    std::size_t size() const { return values_.size() / validator_.dim_; }
    bool full() const { return size() >= kBatch; }
    bool empty() const { return values_.empty(); }
    void clear() { values_.clear(); }
    // The index of the first invalid state, or size() when all are valid.
    std::size_t first_invalid() const {
      if (validator_.slot_->handle == nullptr) return 0;
      return checker_first_invalid(*validator_.slot_->handle, rust::Slice<const double>(values_.data(), values_.size()),
                                   validator_.dim_);
    }

   private:
    const BatchMotionValidator &validator_;
    std::vector<double> values_;
  };

  void count(bool valid) const {
    if (valid)
      valid_++;
    else
      invalid_++;
  }

  std::shared_ptr<const CheckerSlot> slot_;
  const ob::StateSpace *space_;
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

// A planner whose own generator (OMPL's `rng_` member, for goal bias and the like, drawn
// from the process-global seed sequence when the planner is made) can be reseeded for one
// query, so that the query gives the same plan whenever it is planned.
class Reseedable {
 public:
  virtual ~Reseedable() = default;
  virtual void reseed(std::uint64_t seed) = 0;
};

// Planner `P` of the table, Reseedable: its `rng_` when it has one it lets subclasses reach
// (RRT, RRTstar, PRM, EST, ...), nothing otherwise.
template <class P>
class Seeded : public P, public Reseedable {
 public:
  explicit Seeded(const ob::SpaceInformationPtr &si) : P(si) {}

  void reseed(std::uint64_t seed) override { reseed_rng(this, seed, 0); }

 private:
  template <class Q>
  static auto reseed_rng(Q *planner, std::uint64_t seed, int)
      -> decltype(planner->rng_.setLocalSeed(std::uint_fast32_t{}), void()) {
    planner->rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
  template <class Q>
  static void reseed_rng(Q *, std::uint64_t, long) {}
};

// RRTConnect (OMPL 1.5.2) never draws from its `rng_`: seeding it would only cost time.
template <>
void Seeded<og::RRTConnect>::reseed(std::uint64_t) {}

using Allocator = ob::PlannerPtr (*)(const ob::SpaceInformationPtr &);

template <class P>
ob::PlannerPtr allocate(const ob::SpaceInformationPtr &si) {
  return std::make_shared<Seeded<P>>(si);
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

ob::SpaceInformationPtr make_space_information(const std::shared_ptr<const CheckerSlot> &checker,
                                               rust::Slice<const double> lower, rust::Slice<const double> upper,
                                               const std::shared_ptr<SamplerSeeds> &seeds, double resolution) {
  auto space = make_space(lower, upper);
  // Each sampler of a query (PRM has two, pRRT one per thread, a benchmark one per run and
  // planner) gets its own stream.
  space->setStateSamplerAllocator(
      [seeds](const ob::StateSpace *s) -> ob::StateSamplerPtr { return seeds->allocate(s); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<RustChecker>(si.get(), checker));
  si->setMotionValidator(std::make_shared<BatchMotionValidator>(si.get(), checker));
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

// ---------------------------------------------------------------------------------------
// Planner sessions

namespace {

// The stream of a query's seed that the planner's own generator draws from (the simplifier
// draws from stream 0, the samplers from streams 1, 2, ...).
constexpr std::uint64_t kPlannerStream = std::uint64_t{1} << 63;

}  // namespace

struct Session::Impl {
  std::shared_ptr<detail::CheckerSlot> slot = std::make_shared<detail::CheckerSlot>();
  std::shared_ptr<detail::SamplerSeeds> seeds = std::make_shared<detail::SamplerSeeds>(0);
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  ob::PlannerPtr planner;
  detail::Reseedable *reseedable = nullptr;
  std::shared_ptr<detail::SeededSimplifier> simplifier;
  std::size_t dim = 0;
  std::size_t rejected = 0;
  bool stop_at_first_solution = false;
  // Whether a query set the planner up: the next one clears it first.
  bool used = false;
};

Session::Session(const SessionRequest &request) : impl_(std::make_unique<Impl>()) {
  using namespace detail;
  Impl &s = *impl_;
  s.dim = request.lower.size();
  s.si = make_space_information(s.slot, request.lower, request.upper, s.seeds, request.resolution);
  s.pdef = std::make_shared<ob::ProblemDefinition>(s.si);
  s.planner = allocate_planner(std::string(request.planner), s.si);
  s.reseedable = dynamic_cast<Reseedable *>(s.planner.get());
  s.planner->setProblemDefinition(s.pdef);
  s.rejected = set_params(*s.planner, request.params);
  s.simplifier = std::make_shared<SeededSimplifier>(s.si, 0);
  s.stop_at_first_solution = request.stop_at_first_solution;
}

Session::~Session() = default;

std::size_t Session::rejected_param() const { return impl_->rejected; }

PlanOutcome Session::plan(const CheckerHandle &checker, const QueryRequest &request) {
  using namespace detail;
  Impl &s = *impl_;
  PlanOutcome outcome{false, rust::String(), 0.0, rust::Vec<double>()};

  // The query's problem: a set-up planner is cleared (its trees, roadmap, samplers and
  // input states), the problem's start, goals and solutions replaced (its objective kept).
  if (s.used) {
    s.planner->clear();
    s.pdef->clearSolutionPaths();
    s.pdef->clearStartStates();
    s.pdef->clearGoal();
  }
  set_problem(*s.pdef, request.start, request.goals, s.stop_at_first_solution && !s.used);
  // The query's seed, wherever a generator survives the clearing.
  s.seeds->restart(request.seed);
  if (s.reseedable != nullptr) s.reseedable->reseed(mix_seed(request.seed, kPlannerStream));
  if (request.simplify) s.simplifier->reseed(mix_seed(request.seed, 0));
  // The checker, for this call only, whatever happens.
  struct Borrow {
    CheckerSlot &slot;
    ~Borrow() { slot.handle = nullptr; }
  } borrow{*s.slot};
  s.slot->handle = &checker;
  if (!s.used) {
    s.used = true;
    s.planner->setup();
  }

  // Time limit, cancellation and checker panics, all decided on the Rust side (the same test
  // makes the checker answer "invalid" at once when it holds, see src/motion/ompl.rs): it
  // covers solving and simplifying.
  const ob::PlannerTerminationCondition stop([&checker] { return checker_should_stop(checker); });
  ob::PlannerTerminationCondition ptc = stop;
  if (s.stop_at_first_solution)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(s.pdef));
  // The condition's conversion to a PTC captures `this`: it must outlive the solve.
  ob::IterationTerminationCondition iterations(request.max_iterations);
  if (request.max_iterations > 0)
    ptc = ob::plannerOrTerminationCondition(ptc, iterations);

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = s.planner->solve(ptc);
  outcome.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  outcome.status = rust::String(status.asString());
  // A panic or a cancellation is reported by the Rust side, whatever this returns.
  if (!s.pdef->hasExactSolution()) return outcome;

  const og::PathGeometric solution(*s.pdef->getSolutionPath()->as<og::PathGeometric>());
  og::PathGeometric path(solution);
  if (request.simplify) {
    // The remaining time only; not even one round once it is over.
    shorten(*s.simplifier, path, stop);
    // Should the shortened path fail OMPL's own check, keep the planner's checked path.
    // After the deadline every check fails, which also keeps the planner's path.
    if (!path.check()) path = solution;
  }
  for (const ob::State *state : path.getStates()) {
    const double *q = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < s.dim; ++i) outcome.states.push_back(q[i]);
  }
  outcome.solved = true;
  return outcome;
}

std::unique_ptr<Session> new_session(const SessionRequest &request) { return std::make_unique<Session>(request); }

PlanOutcome session_plan(Session &session, const CheckerHandle &checker, const QueryRequest &request) {
  return session.plan(checker, request);
}

// ---------------------------------------------------------------------------------------
// One motion check

MotionCheck check_motion(const CheckerHandle &checker, const MotionCheckRequest &request) {
  using namespace detail;
  auto slot = std::make_shared<CheckerSlot>();
  slot->handle = &checker;
  auto si = make_space_information(slot, request.lower, request.upper, std::make_shared<SamplerSeeds>(0),
                                   request.resolution);
  const ob::MotionValidatorPtr validator =
      request.batched ? si->getMotionValidator() : std::make_shared<ob::DiscreteMotionValidator>(si);
  const std::size_t dim = request.lower.size();
  ob::ScopedState<> from(si->getStateSpace());
  ob::ScopedState<> to(si->getStateSpace());
  copy_in(request.from, 0, dim, from.get());
  copy_in(request.to, 0, dim, to.get());
  MotionCheck out{false, 0.0, 0, 0};
  if (request.in_order) {
    ob::ScopedState<> last(si->getStateSpace());
    std::pair<ob::State *, double> last_valid(last.get(), 0.0);
    out.valid = validator->checkMotion(from.get(), to.get(), last_valid);
    out.last_valid = last_valid.second;
  } else {
    out.valid = validator->checkMotion(from.get(), to.get());
  }
  out.valid_count = validator->getValidMotionCount();
  out.invalid_count = validator->getInvalidMotionCount();
  return out;
}

}  // namespace tetherplan
