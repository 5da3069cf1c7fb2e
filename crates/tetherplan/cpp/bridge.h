// C++ side of the OMPL bridge (see src/motion/ompl.rs for the Rust side and the contract).
//
// Everything here is called from Rust through the cxx bridge. Functions that can throw are
// declared `-> Result<...>` on the Rust side, so a C++ exception becomes a Rust error instead
// of terminating the process.
#pragma once

#include <cstdint>

#include "rust/cxx.h"

namespace tetherplan {

// Defined by the cxx bridge (src/motion/ompl.rs).
struct CheckerHandle;
struct PlanRequest;
struct PlanOutcome;

// Installs the tracing output handler and seeds OMPL's process-global RNG. Rust calls it
// exactly once per process, before anything that creates an OMPL RNG.
void init_process(std::uint64_t seed);
void install_log_handler();

// Names of the planners in the planner table, in table order.
rust::Vec<rust::String> planner_names();

// The parameter names of planner `name` (throws for an unknown name).
rust::Vec<rust::String> planner_params(rust::Str name);

// Plans one motion. `checker` is borrowed for the duration of the call only: every OMPL
// object that refers to it is created and destroyed inside this call.
PlanOutcome plan(const CheckerHandle &checker, const PlanRequest &request);

}  // namespace tetherplan
