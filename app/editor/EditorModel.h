#pragma once
// The editor's model of the document: the runtime Graph being edited, its
// file, its undo history. Every edit from any view goes through here as a
// QUndoCommand, so everything is undoable and every view (graph scene,
// inspector, viewers, cook scheduler) learns of it the same way: by
// observing the Graph through this model's signals, as QtNodes' views observe
// an AbstractGraphModel. The model computes nothing.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <QObject>
#include <QPointF>
#include <QUndoStack>

#include "graph_runtime/Graph.h"

namespace skg {

class EditorModel : public QObject {
  Q_OBJECT
public:
  explicit EditorModel(const NodeRegistry& registry, QObject* parent = nullptr);
  ~EditorModel() override;

  const Graph& graph() const { return graph_; }
  const NodeRegistry& registry() const { return graph_.registry(); }
  QUndoStack& undoStack() { return undo_; }

  // The document. reset() replaces the graph (New, Open, recovery) and clears the history.
  void reset(const Graph& graph, const std::filesystem::path& path);
  const std::filesystem::path& path() const { return path_; }
  void setPath(const std::filesystem::path& path);
  bool isModified() const { return !undo_.isClean(); }
  void markSaved() { undo_.setClean(); }
  // Bumped by every change to the graph: lets late results be recognised as stale.
  std::uint64_t generation() const { return generation_; }

  // Edits. Each is one undo step, validated before it is pushed: a refused
  // edit changes nothing and returns the reason (empty when it was done).
  std::string addNode(const std::string& type, QPointF pos, std::string* newId = nullptr);
  void removeNodes(const std::set<std::string>& ids);
  std::string connectPorts(const std::string& fromNode, const std::string& fromPort, const std::string& toNode,
                           const std::string& toPort);
  void disconnectLink(const Link& link);
  // Parameter edits with the same non-zero mergeKey fold into one undo step
  // (a slider drag, a mouse orbit); call endMerge() when the gesture ends.
  std::string setParam(const std::string& node, const std::string& param, const ParamValue& value, int mergeKey = 0);
  // Several parameters of one node as one step (an orbit moves azimuth and elevation together).
  std::string setParams(const std::string& node, const std::vector<std::pair<std::string, ParamValue>>& values,
                        int mergeKey = 0);
  // One parameter set on several nodes (a multi-selection in the inspector) as one step; all or nothing.
  std::string setParamOnNodes(const std::vector<std::string>& nodes, const std::string& param, const ParamValue& value,
                              int mergeKey = 0);
  // One value set on several (node, parameter) targets (an exposed graph parameter) as one step.
  std::string setParamTargets(const std::vector<std::pair<std::string, std::string>>& targets, const ParamValue& value,
                              int mergeKey = 0);
  std::string resetParam(const std::string& node, const std::string& param);
  // Renames a node; links, a preset's exposed targets and named outputs
  // follow (one undo step). Returns why not, or empty.
  std::string renameNode(const std::string& from, const std::string& to);
  // Bypasses the nodes (or brings them back) as one undo step; returns why not
  // (a type that cannot be bypassed: nothing is changed), or empty.
  std::string setBypassed(const std::set<std::string>& ids, bool on);
  void endMerge() { ++mergeSerial_; }
  int mergeSerial() const { return mergeSerial_; }
  void moveNodes(const std::map<std::string, QPointF>& from, const std::map<std::string, QPointF>& to);
  // Adds a fragment (paste, duplicate, Insert Preset) with fresh ids, moved so
  // its top-left node lands at `at`. Returns the new ids, or throws GraphError.
  std::vector<std::string> addFragment(const Graph& fragment, QPointF at, const QString& label);
  // Replaces a graph instance's contents (GraphInstance.h) as one undo step;
  // `lost` receives what could not be kept. Returns why not, or empty.
  std::string setInstance(const std::string& id, std::shared_ptr<const GraphInstance> instance, const QString& label,
                          std::vector<std::string>* lost = nullptr);
  // Editor state kept in the graph's metadata (frames and comments).
  void setMetadata(const nlohmann::json& metadata, const QString& label);

  static QPointF nodePosition(const GraphNode& node);

  // Used by the undo commands only: raw access, observed as any edit.
  Graph& mutableGraph() { return graph_; }

Q_SIGNALS:
  void graphReset();
  void nodeAdded(const std::string& id);
  void nodeRemoved(const std::string& id);
  void linkAdded(const skg::Link& link);
  void linkRemoved(const skg::Link& link);
  void paramChanged(const std::string& node, const std::string& param);
  void uiChanged(const std::string& node);
  void bypassChanged(const std::string& node);
  void metadataChanged();
  void dirtied(const std::set<std::string>& ids);
  void pathChanged();

private:
  struct ParamEdit {
    std::string node, param;
    ParamValue value;
  };
  std::string pushParamEdits(const std::vector<ParamEdit>& edits, int mergeKey);
  // Turns the Graph's observer calls into this model's signals (a separate
  // object: GraphObserver's method names are the signals' names).
  struct Relay;
  std::unique_ptr<Relay> relay_;
  Graph graph_;
  QUndoStack undo_;
  std::filesystem::path path_;
  std::uint64_t generation_ = 0;
  int mergeSerial_ = 1;
  friend struct Relay;
};

}  // namespace skg
