#pragma once
// Graph instances in the editor (graph_runtime/GraphInstance.h): Insert
// Preset places a preset as one node; double-clicking an instance opens what
// is inside it in a window of its own (the preset's file when it is on the
// search path, read-only for a shipped one, else a copy of the embedded
// contents); and each instance whose preset has changed since it was placed
// says so on the node and offers Update (one undo step).

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include <QObject>
#include <QPointF>

namespace skg {

class EditorModel;
struct GraphInstance;

// Places the preset file as an instance whose top-left lands at `at`; returns
// why not, or empty (and the new id in `id`).
std::string placeInstance(EditorModel& model, const std::filesystem::path& preset, QPointF at, std::string* id = nullptr);

// Watches the document's instances against the presets on the search path.
class InstanceUpdates : public QObject {
  Q_OBJECT
public:
  InstanceUpdates(EditorModel& model, std::filesystem::path presetDir, QObject* parent = nullptr);

  struct Available {
    std::filesystem::path file;  // the preset as it is now
    int revision = 1;            // its metadata.revision
  };
  // The preset file an instance came from, found by name on the search path.
  std::optional<std::filesystem::path> presetFile(const GraphInstance& instance) const;
  // Set when the preset no longer matches what the instance holds.
  std::optional<Available> updateFor(const std::string& id) const;
  // Re-reads the presets (only files whose time or size changed) and the
  // document's instances; emits changed() when what is available differs.
  void refresh();
  // Replaces the instance's contents with the preset as it is now (one undo
  // step); returns the message for the status bar.
  QString update(const std::string& id);

Q_SIGNALS:
  void changed();

private:
  struct Read {
    std::filesystem::file_time_type time;
    std::uintmax_t size = 0;
    std::string hash;  // contentHashOf, or empty when it cannot be read
    int revision = 1;
  };
  const Read& read(const std::filesystem::path& file);

  EditorModel& model_;
  std::filesystem::path presetDir_;
  std::map<std::filesystem::path, Read> files_;
  std::map<std::string, Available> available_;
};

}  // namespace skg
