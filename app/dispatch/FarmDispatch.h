#pragma once
// skingraph-cook --dispatch slurm|local: plans a cook as farm jobs
// (FarmPlan.h), writes one script per job, runs them through a backend
// (FarmBackend.h) and reports how each ended (docs/farm.md).
//
// Layout, under the output folder:
//   .skingraph-farm/<run>/plan.json        the plan: jobs, targets, dependencies, commands
//   .skingraph-farm/<run>/jobs/<job>.sh    what each job runs (task N: a skingraph-cook)
//   .skingraph-farm/<run>/logs/            the jobs' output
//   .skingraph-farm/<run>/reports/         each task's cook report
// <run> is a UTC time stamp and the process id, so runs never mix.

#include <iosfwd>

#include "CookCommandLine.h"
#include "graph_runtime/NodeRegistry.h"

namespace skg {

int runDispatch(const CookCommandLine& cl, const NodeRegistry& registry, std::ostream& out, std::ostream& err);

}  // namespace skg
