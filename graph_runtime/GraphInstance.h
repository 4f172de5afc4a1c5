#pragma once
// Graph instances: a preset (or any graph file) placed as one node, as
// Substance Designer's graph instance or Gaffer's Reference.
//
// An instance node's type is made from its contents' preset metadata
// (Preset.h): one input port per named input, one output port per named
// output, one parameter per exposed parameter (its label, range and doc; the
// default is the value the contents hold). The contents are embedded: a copy
// of the preset taken when it was placed, with its relative file paths
// rewritten to resolve against the host graph's folder, so a host file cooks
// the same on any machine and never changes because a shared preset did.
// The instance records the preset's name, its revision (metadata.revision)
// and a content hash of the preset as it was placed; when the preset on the
// search path no longer matches that hash the editor offers to update, which
// replaces the contents and keeps the parameter values and links that still
// fit (replaceInstance). The preset file goes through the same chained
// upgrader as any graph file, and so does the embedded copy when a host file
// is read.
//
// Identity: an instance computes nothing itself. Before a cook, the
// evaluator flattens every instance (flattenInstances): the contents' nodes
// that its outputs need are copied in under ids "instance/inner" (a '/'
// cannot appear in a user's id), with the exposed parameters' values applied
// and the named inputs linked to what feeds the instance; the instance's own
// id is left as a boundary node that forwards the inner outputs. Every inner
// node then hashes by its contents exactly as a top-level node does, so two
// instances with equal contents, parameters and inputs share cache entries,
// and an edit of one exposed parameter recomputes only what depends on it.
// The contents' sinks are not cooked: an instance gives only its outputs.
// Instances may nest, up to kMaxInstanceDepth levels.

#include <filesystem>
#include <memory>
#include <string>

#include "Graph.h"
#include "Preset.h"

namespace skg {

inline constexpr int kMaxInstanceDepth = 8;

struct GraphInstance {
  std::string preset;      // the preset's name (its file stem)
  int revision = 1;        // the preset's metadata.revision when placed
  std::string sourceHash;  // contentHashOf(the preset as placed), hex: tells an updated preset apart
  Graph contents;
  PresetInfo info;
  NodeTypeInfo type;       // the instance node's ports and parameters
  NodeTypeInfo boundary;   // what flattening leaves under the instance's id (forwardsInputs)

  explicit GraphInstance(Graph g) : contents(std::move(g)) {}
};
using GraphInstancePtr = std::shared_ptr<const GraphInstance>;

// Checks the contents' preset metadata (at least one named output) and makes
// the instance's type. Throws GraphError naming `source`.
GraphInstancePtr makeGraphInstance(Graph contents, std::string preset, int revision, std::string sourceHash,
                                   const std::string& source);

// A content hash of a graph as its file would say it (nodes, parameters,
// links, metadata; not where it lies), hex.
std::string contentHashOf(const Graph& graph);

// The preset's revision: metadata.revision, a positive integer, 1 when absent.
int presetRevision(const Graph& preset, const std::string& source);

// Loads a preset (or any graph file) as an instance whose relative paths
// resolve against `hostDir`, the folder of the graph it goes into.
GraphInstancePtr instanceFromFile(const std::filesystem::path& file, const NodeRegistry& registry,
                                  const std::filesystem::path& hostDir);

// The same instance with every relative input path inside it (nested
// instances too) rewritten from `fromDir` to `toDir`; null when nothing changed.
GraphInstancePtr rebasedInstance(const GraphInstance& instance, const std::filesystem::path& fromDir,
                                 const std::filesystem::path& toDir);

// Replaces node `id`'s instance (an update to a newer preset): keeps the id,
// position, bypass, the parameter values the user set (those that differ
// from the old contents' defaults) whose name and type still fit, and the
// links whose ports still exist; values left at their default take the new
// contents' default. Returns one line per value or link that
// could not be kept. One undo step in the editor (a whole-graph edit).
std::vector<std::string> replaceInstance(Graph& graph, const std::string& id, GraphInstancePtr instance);

bool hasInstances(const Graph& graph);
// The graph with every instance expanded (see above); a graph without any is returned as is.
Graph flattenInstances(const Graph& graph);

// A node of the graph or, for an id "instance/inner/...", of an instance's
// contents (an inner node a cook reports); null when there is none.
const GraphNode* findNodeDeep(const Graph& graph, const std::string& id);

}  // namespace skg
