// OMPL's own benchmark (ompl::tools::Benchmark) on one motion query: one SimpleSetup over the
// bridge's joint space and Rust checker, one planner per named configuration, OMPL's log file.

#include "tetherplan/cpp/benchmark.h"

#include <fstream>
#include <stdexcept>
#include <string>

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include "tetherplan/cpp/problem.h"
#include "tetherplan/src/motion/ompl.rs.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

namespace tetherplan {
namespace {

// Thrown from the benchmark's run events once the checker panicked. Benchmark catches only
// std::runtime_error around its events, so this one stops the whole benchmark (the events
// run on the calling thread, outside the planner).
class CheckerAborted : public std::logic_error {
 public:
  CheckerAborted() : std::logic_error("the state validity checker panicked") {}
};

// Benchmark swaps OMPL's process-wide output handler out while it runs and puts the old one
// back only when it completes; this puts it back whatever happens.
class RestoreOutputHandler {
 public:
  RestoreOutputHandler() : handler_(ompl::msg::getOutputHandler()) {}
  ~RestoreOutputHandler() { ompl::msg::useOutputHandler(handler_); }
  RestoreOutputHandler(const RestoreOutputHandler &) = delete;
  RestoreOutputHandler &operator=(const RestoreOutputHandler &) = delete;

 private:
  ompl::msg::OutputHandler *handler_;
};

}  // namespace

BenchOutcome benchmark(const CheckerHandle &checker, const BenchRequest &request) {
  using namespace detail;
  BenchOutcome outcome{false, 0, 0, false, false};

  auto slot = std::make_shared<CheckerSlot>();
  slot->handle = &checker;
  auto si = make_space_information(slot, request.lower, request.upper, std::make_shared<SamplerSeeds>(request.seed),
                                   request.resolution);
  og::SimpleSetup setup(si);
  set_problem(*setup.getProblemDefinition(), request.start, request.goals, request.stop_at_first_solution);

  ot::Benchmark bench(setup, std::string(request.experiment));
  for (std::size_t p = 0; p < request.planners.size(); ++p) {
    const auto &config = request.planners[p];
    auto planner = allocate_planner(std::string(config.planner), si);
    const std::size_t rejected = set_params(*planner, rust::Slice<const Param>(config.params.data(), config.params.size()));
    if (rejected < config.params.size()) {
      outcome.rejected_param = true;
      outcome.rejected_planner = p;
      outcome.rejected_index = rejected;
      return outcome;
    }
    // The log (and Planner Arena) names each planner `geometric_<name>`: the config's name
    // keeps several configurations of one planner apart.
    planner->setName(std::string(config.name));
    if (p == 0) setup.setPlanner(planner);  // else SimpleSetup allocates a default planner
    bench.addPlanner(planner);
  }
  // Benchmark simplifies with the SimpleSetup's simplifier, which setup() creates with the
  // goal set (its goal search crashes OMPL 1.5.2 on a GoalStates goal) and an unseeded
  // generator: ours replaces it, as plan() simplifies.
  setup.setup();
  setup.getPathSimplifier() = make_simplifier(si, mix_seed(request.seed, 0));
  auto stop_if_aborted = [&checker] {
    if (checker_should_stop(checker)) throw CheckerAborted();
  };
  bench.setPreRunEvent([stop_if_aborted](const ob::PlannerPtr &) { stop_if_aborted(); });
  bench.setPostRunEvent([stop_if_aborted](const ob::PlannerPtr &, ot::Benchmark::RunProperties &) {
    stop_if_aborted();
  });

  ot::Benchmark::Request run_request(request.time_limit_s, request.max_memory_mb, request.runs);
  run_request.displayProgress = false;
  run_request.saveConsoleOutput = false;  // else a console file lands in the working directory
  run_request.simplify = request.simplify;
  {
    RestoreOutputHandler restore;
    try {
      bench.benchmark(run_request);
    } catch (const CheckerAborted &) {
      outcome.aborted = true;
      return outcome;
    }
  }
  // saveResultsToFile would fall back to a file of its own in the working directory.
  std::ofstream log(std::string(request.log_path));
  outcome.saved = log.good() && bench.saveResultsToStream(log);
  log.close();
  outcome.saved = outcome.saved && !log.fail();
  return outcome;
}

}  // namespace tetherplan
