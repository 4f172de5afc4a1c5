#pragma once
// How a cook is split into farm jobs (skingraph-cook --dispatch; docs/farm.md).
//
// Every job is an ordinary skingraph-cook of the same graph, with the same
// overrides, restricted to some nodes (--only) and sharing one content-
// addressed disk cache: a job finds what the jobs before it computed as cache
// entries, under the same hashes a single cook would use. So a farm cook
// gives the same bytes as a local one, and any job can be run again.
//
// The split (planFarmCook):
//  - each expensive node (NodeTypeInfo::farmJob: synthesis, splines, renders)
//    is a job of its own, which waits for the jobs whose results it reads;
//  - the cheap nodes that feed them and depend on no expensive node are one
//    "prep" job, so they are computed once, not once per expensive job;
//  - every sink runs in the final "sinks" job, which also computes the cheap
//    nodes between the expensive ones and the sinks.
// A cheap node that two expensive jobs need below a third is computed by
// both: cheap by definition, and identical (the cache keeps one).
//
// Wedges (planWedge): the nodes that no varied parameter reaches are one
// "common" job; then one array job cooks every variant in full, each task
// reading the common results from the cache.

#include <string>
#include <vector>

#include "CookCommandLine.h"
#include "graph_runtime/Graph.h"

namespace skg {

struct FarmJob {
  std::string name;                  // unique in the plan, safe in a file name
  std::vector<std::string> targets;  // the nodes it cooks (--only)
  std::vector<int> after;            // the jobs it waits for (indices of earlier jobs)
  bool perVariant = false;           // a job array: one task per wedge variant
};

struct WedgeAxis {
  std::string node, param;           // node empty: a preset's exposed parameter
  std::vector<std::string> values;   // as --set would take them
};

struct WedgeVariant {
  std::string name;                  // its output folder: "grow_nose.seed-3"
  std::vector<ParamOverride> overrides;
};

struct FarmPlan {
  std::vector<FarmJob> jobs;          // in submission order: a job comes after those it waits for
  std::vector<WedgeVariant> variants; // empty unless the plan is a wedge
};

FarmPlan planFarmCook(const Graph& graph, const std::vector<std::string>& sinks);
// `varied`: the nodes whose parameters the wedge sets.
FarmPlan planWedge(const Graph& graph, const std::vector<std::string>& sinks, const std::vector<std::string>& varied,
                   std::vector<WedgeVariant> variants);

// NODE.PARAM=v1,v2,... or NAME=v1,v2,...; throws std::invalid_argument naming the text.
WedgeAxis parseWedge(const std::string& text);
// The cross product of the axes, in order (the last axis varies fastest);
// throws std::invalid_argument past kMaxWedgeVariants.
constexpr std::size_t kMaxWedgeVariants = 10000;
std::vector<WedgeVariant> wedgeVariants(const std::vector<WedgeAxis>& axes);

// Letters, digits, '.', '_' and '-' kept, anything else '_': a job or folder name.
std::string safeName(const std::string& text);

}  // namespace skg
