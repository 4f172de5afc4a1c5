#pragma once
// Saving, autosave and crash recovery for the editor's documents.
//
// Saves are atomic (a temporary file beside the target, flushed, then renamed
// over it), so a kill at any moment leaves the previous file or the new one.
// While a document has unsaved edits the editor autosaves it every 30 s into
// the autosave folder (SKINGRAPH_AUTOSAVE_DIR, else the user's data folder);
// a clean close or a save removes that copy, so copies found at start-up are
// what a crash left behind, and the editor offers to recover them.
//
// An autosave belongs to one window of one running editor: beside it, an owner
// lock ("<autosave>.owner") records the host, PID and process start time of the
// editor that writes it, and lives as long as that window does. Recovery is
// offered only for autosaves whose owner is gone (no lock, or a lock whose
// process no longer runs on this host, the start time telling a reused PID
// apart), so a second editor never offers, or deletes, a live one's work.
// A lock written on another host is taken as live: that host's editor is the
// one that can tell.

#include <filesystem>
#include <string>
#include <vector>

#include "graph_runtime/Graph.h"

namespace skg {

void saveDocument(const Graph& graph, const std::filesystem::path& path);

std::filesystem::path autosaveDir();
// One autosave file per document and window (by the document's path and the window).
std::filesystem::path autosavePathFor(const std::filesystem::path& document, const std::string& windowTag);
// Writes the graph plus the document's own path (in metadata.autosave_of).
void writeAutosave(const Graph& graph, const std::filesystem::path& document, const std::filesystem::path& autosaveFile);

// The owner lock: written by writeAutosave, removed (keeping the autosave, as a
// crash would) when the window goes away, removed with it by discardAutosave.
void releaseAutosave(const std::filesystem::path& autosaveFile);
void discardAutosave(const std::filesystem::path& autosaveFile);
bool autosaveOwnerIsRunning(const std::filesystem::path& autosaveFile);

struct Recovery {
  std::filesystem::path autosaveFile;
  std::filesystem::path document;  // empty for an untitled document
  std::filesystem::file_time_type written;
};
std::vector<Recovery> findRecoveries();  // orphaned autosaves only, newest first
// The recovered graph (autosave_of removed) and the document it belongs to.
Graph loadRecovery(const Recovery& recovery, const NodeRegistry& registry);

}  // namespace skg
