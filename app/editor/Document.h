#pragma once
// Saving, autosave and crash recovery for the editor's documents.
//
// Saves are atomic (a temporary file beside the target, flushed, then renamed
// over it), so a kill at any moment leaves the previous file or the new one.
// While a document has unsaved edits the editor autosaves it every 30 s into
// the autosave folder (SKINGRAPH_AUTOSAVE_DIR, else the user's data folder);
// a clean close or a save removes that copy, so copies found at start-up are
// what a crash left behind, and the editor offers to recover them.

#include <filesystem>
#include <string>
#include <vector>

#include "graph_runtime/Graph.h"

namespace skg {

void saveDocument(const Graph& graph, const std::filesystem::path& path);

std::filesystem::path autosaveDir();
// One autosave file per document (by its path; untitled documents by window).
std::filesystem::path autosavePathFor(const std::filesystem::path& document, const std::string& windowTag);
// Writes the graph plus the document's own path (in metadata.autosave_of).
void writeAutosave(const Graph& graph, const std::filesystem::path& document, const std::filesystem::path& autosaveFile);

struct Recovery {
  std::filesystem::path autosaveFile;
  std::filesystem::path document;  // empty for an untitled document
  std::filesystem::file_time_type written;
};
std::vector<Recovery> findRecoveries();
// The recovered graph (autosave_of removed) and the document it belongs to.
Graph loadRecovery(const Recovery& recovery, const NodeRegistry& registry);

}  // namespace skg
