// C++ side of the OMPL benchmark entry point (see src/motion/ompl/benchmark.rs).
#pragma once

#include "rust/cxx.h"

namespace tetherplan {

// Defined by the cxx bridge (src/motion/ompl.rs).
struct CheckerHandle;
struct BenchRequest;
struct BenchOutcome;

// Runs OMPL's tools::Benchmark on one motion query with every planner of the request and
// saves OMPL's benchmark log. `checker` is borrowed for the duration of the call only.
BenchOutcome benchmark(const CheckerHandle &checker, const BenchRequest &request);

}  // namespace tetherplan
