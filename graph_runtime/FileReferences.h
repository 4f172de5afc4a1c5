#pragma once
// A graph's references to files it reads, seen from its folder: which are
// missing, and the same references rewritten for another folder (Save As).
//
// Paths inside a graph file are relative to its folder (Graph::baseDir).
// Saving a graph into another folder kept the text of every path, so its
// relative inputs then named files that are not there: the copy failed to
// cook and reopened red while the editor stayed green. rebaseInputPaths
// rewrites each relative Read or ReadFolder path so that it names the same
// file from the new folder: relative again where one exists (../captures),
// absolute where none does. Absolute paths are kept, and so are Write
// paths (outputs): a copy writes its outputs next to itself, as a shipped
// preset's copy does, rather than over the original's.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "Graph.h"

namespace skg {

struct GraphInstance;

// Paths inside a graph instance's contents resolve against the host graph's
// folder (GraphInstance.h); their references name the node "instance/inner".
struct FileReference {
  std::string node, param;
  std::string value;               // as written in the graph
  std::filesystem::path resolved;  // against the graph's folder
  bool folder = false;             // a ReadFolder parameter
};

// Every non-empty Read and ReadFolder parameter, in node and parameter order.
std::vector<FileReference> inputFileReferences(const Graph& graph);

// Those that name nothing on disk, or a file where a folder is wanted (and
// the other way round): what the editor marks on the node as the graph opens.
std::vector<FileReference> missingInputFiles(const Graph& graph);
// "file not found: /abs/path" and the like, for a node's badge.
std::string describeMissing(const FileReference& ref);

struct PathChange {
  std::string node, param, before, after;
  // For a graph instance whose contents changed: the rebased instance (param, before and after empty).
  std::shared_ptr<const GraphInstance> instance;
};

// The relative input paths rewritten to name the same files from newDir,
// inside graph instances too; returns what changed. Sets nothing else
// (baseDir included).
std::vector<PathChange> rebaseInputPaths(Graph& graph, const std::filesystem::path& newDir);

}  // namespace skg
