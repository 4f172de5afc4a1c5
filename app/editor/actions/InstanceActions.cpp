#include "InstanceActions.h"

#include <algorithm>

#include "app/editor/EditorModel.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/GraphInstance.h"
#include "graph_runtime/Preset.h"

namespace skg {

namespace fs = std::filesystem;

std::string placeInstance(EditorModel& model, const fs::path& preset, QPointF at, std::string* id) {
  try {
    const fs::path hostDir = model.graph().baseDir.empty() ? fs::current_path() : model.graph().baseDir;
    const GraphInstancePtr inst = instanceFromFile(preset, model.registry(), hostDir);
    Graph fragment(model.registry());
    fragment.addInstance(inst);
    const auto ids = model.addFragment(fragment, at, "Insert preset " + QString::fromStdString(inst->preset));
    if (id && !ids.empty()) *id = ids.front();
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

InstanceUpdates::InstanceUpdates(EditorModel& model, fs::path presetDir, QObject* parent)
    : QObject(parent), model_(model), presetDir_(std::move(presetDir)) {}

std::optional<fs::path> InstanceUpdates::presetFile(const GraphInstance& instance) const {
  for (const PresetEntry& e : findPresets(presetSearchPath(presetDir_)))
    if (e.name == instance.preset) return e.path;
  return std::nullopt;
}

const InstanceUpdates::Read& InstanceUpdates::read(const fs::path& file) {
  std::error_code ec;
  const auto time = fs::last_write_time(file, ec);
  const auto size = fs::file_size(file, ec);
  Read& r = files_[file];
  if (!r.hash.empty() && r.time == time && r.size == size) return r;
  r = {time, size, {}, 1};
  try {
    const Graph g = loadGraph(file, model_.registry());
    r.hash = contentHashOf(g);
    r.revision = presetRevision(g, file.string());
  } catch (const std::exception&) {
    r.hash.clear();  // a broken preset offers no update; opening it says why
  }
  return r;
}

void InstanceUpdates::refresh() {
  std::map<std::string, Available> now;
  const std::vector<PresetEntry> presets = findPresets(presetSearchPath(presetDir_));
  for (const auto& [id, n] : model_.graph().nodes()) {
    if (!n.instance) continue;
    const std::string& name = n.instance->preset;
    const auto e = std::find_if(presets.begin(), presets.end(), [&](const PresetEntry& p) { return p.name == name; });
    if (e == presets.end()) continue;
    const Read& r = read(e->path);
    // A hand-written instance without a source hash is compared by what it holds.
    const std::string held = n.instance->sourceHash.empty() ? contentHashOf(n.instance->contents) : n.instance->sourceHash;
    if (!r.hash.empty() && r.hash != held) now[id] = {e->path, r.revision};
  }
  const bool differs = now.size() != available_.size() ||
                       !std::equal(now.begin(), now.end(), available_.begin(), [](const auto& a, const auto& b) {
                         return a.first == b.first && a.second.file == b.second.file && a.second.revision == b.second.revision;
                       });
  available_ = std::move(now);
  if (differs) Q_EMIT changed();
}

std::optional<InstanceUpdates::Available> InstanceUpdates::updateFor(const std::string& id) const {
  const auto it = available_.find(id);
  if (it == available_.end()) return std::nullopt;
  return it->second;
}

QString InstanceUpdates::update(const std::string& id) {
  const std::optional<Available> a = updateFor(id);
  if (!a) return QString("%1 is up to date with its preset").arg(QString::fromStdString(id));
  try {
    const fs::path hostDir = model_.graph().baseDir.empty() ? fs::current_path() : model_.graph().baseDir;
    const GraphInstancePtr inst = instanceFromFile(a->file, model_.registry(), hostDir);
    std::vector<std::string> lost;
    const int before = model_.graph().node(id).instance->revision;
    const std::string why = model_.setInstance(id, inst, QString("Update %1 from its preset").arg(QString::fromStdString(id)), &lost);
    if (!why.empty()) return QString::fromStdString(why);
    refresh();
    QString text = QString("Updated %1 from %2 (revision %3 to %4)")
                       .arg(QString::fromStdString(id), QString::fromStdString(a->file.string()))
                       .arg(before)
                       .arg(inst->revision);
    for (const std::string& l : lost) text += "; " + QString::fromStdString(l);
    return text;
  } catch (const std::exception& e) {
    return QString("Cannot update %1: %2").arg(QString::fromStdString(id), e.what());
  }
}

}  // namespace skg
