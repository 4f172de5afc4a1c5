#pragma once
// What a cook starts from, as the command line names it: the graph (a file,
// or a preset by name), the --params files and the overrides, applied with
// the one path rule: paths inside a graph file are relative to its folder,
// paths on the command line to the working folder.

#include <filesystem>
#include <ostream>
#include <vector>

#include "CookCommandLine.h"
#include "graph_runtime/Runtime.h"

namespace skg {

// The graph file `arg` names: itself when it exists; otherwise, for a bare
// name ("nose", "nose.json"), the first preset of that name on the search
// path (a shadowed one is reported on `err`). Throws GraphError when it is
// neither.
std::filesystem::path resolveGraphArgument(const std::filesystem::path& arg, const std::filesystem::path& shippedPresets,
                                           std::ostream& err);

// The overrides of a --params file: a JSON object whose keys are NODE.PARAM or
// an exposed NAME; a string value is taken as written, any other as its JSON
// text. Throws GraphError naming the file and the JSON pointer.
std::vector<ParamOverride> readParamsFile(const std::filesystem::path& file);

// Applies `overrides` in order. A relative path given to an input file or
// folder parameter is made absolute against the working folder first (an
// output path stays relative to --output-dir). Throws GraphError naming
// where the override came from.
void applyOverrides(Graph& graph, const PresetInfo& preset, std::vector<ParamOverride>& overrides);

}  // namespace skg
