// C++ side of the OMPL bridge (see src/motion/ompl.rs for the Rust side and the contract).
//
// Everything here is called from Rust through the cxx bridge. Functions that can throw are
// declared `-> Result<...>` on the Rust side, so a C++ exception becomes a Rust error instead
// of terminating the process.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "rust/cxx.h"

namespace tetherplan {

// Defined by the cxx bridge (src/motion/ompl.rs).
struct CheckerHandle;
struct SessionRequest;
struct QueryRequest;
struct PlanOutcome;
struct MotionCheckRequest;
struct MotionCheck;

// Installs the tracing output handler and seeds OMPL's process-global RNG. Rust calls it
// exactly once per process, before anything that creates an OMPL RNG.
void init_process(std::uint64_t seed);
void install_log_handler();

// Names of the planners in the planner table, in table order.
rust::Vec<rust::String> planner_names();

// The parameter names of planner `name` (throws for an unknown name).
rust::Vec<rust::String> planner_params(rust::Str name);

// OMPL's space information, problem definition and planner for one joint space and one
// planner configuration, kept across queries: each query sets the checker, the start and
// the goals, plans, and clears the planner. Not for several threads at once.
class Session {
 public:
  explicit Session(const SessionRequest &request);
  ~Session();
  Session(const Session &) = delete;
  Session &operator=(const Session &) = delete;

  // The index of the first parameter the planner refused, or the number of parameters.
  std::size_t rejected_param() const;

  // Plans one query. `checker` is borrowed for the duration of the call only: the session
  // forgets it before returning.
  PlanOutcome plan(const CheckerHandle &checker, const QueryRequest &request);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A session for `request`'s space and planner (throws for an unknown planner).
std::unique_ptr<Session> new_session(const SessionRequest &request);

// Plans one query with `session` (see Session::plan).
PlanOutcome session_plan(Session &session, const CheckerHandle &checker, const QueryRequest &request);

// Checks one motion with OMPL's DiscreteMotionValidator or the bridge's batched validator.
MotionCheck check_motion(const CheckerHandle &checker, const MotionCheckRequest &request);

}  // namespace tetherplan
