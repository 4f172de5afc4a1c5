#pragma once
// The undo commands behind EditorModel's edits. Each applies itself to the
// model's Graph through the Graph's own validated API, so redo/undo can only
// produce graphs the API would accept.

#include <map>
#include <set>
#include <string>
#include <vector>

#include <QPointF>
#include <QUndoCommand>

#include "graph_runtime/Graph.h"

namespace skg {

class EditorModel;

// Adds (redo) or removes (undo) a fragment's nodes, keeping their ids.
class AddFragmentCommand : public QUndoCommand {
public:
  AddFragmentCommand(EditorModel& model, Graph fragment, const QString& label);
  void redo() override;
  void undo() override;

private:
  EditorModel& model_;
  Graph fragment_;
};

// Removes nodes with every link touching them; undo restores all of it.
class RemoveNodesCommand : public QUndoCommand {
public:
  RemoveNodesCommand(EditorModel& model, const std::set<std::string>& ids);
  void redo() override;
  void undo() override;

private:
  EditorModel& model_;
  Graph removed_;
  std::vector<Link> cut_;
  // The metadata before, and without references to the removed nodes (exposed targets, named ports).
  nlohmann::json metadataBefore_, metadataAfter_;
};

// Connects two ports; undo restores the link the input had before, if any.
class ConnectCommand : public QUndoCommand {
public:
  ConnectCommand(EditorModel& model, Link link, std::vector<Link> replaced);
  void redo() override;
  void undo() override;

private:
  EditorModel& model_;
  Link link_;
  std::vector<Link> replaced_;
};

class DisconnectCommand : public QUndoCommand {
public:
  DisconnectCommand(EditorModel& model, Link link);
  void redo() override;
  void undo() override;

private:
  EditorModel& model_;
  Link link_;
};

// Parameter values of one node (one, or a few edited together such as an
// orbit's azimuth and elevation); consecutive edits of the same parameters in
// one gesture merge into one step.
class SetParamCommand : public QUndoCommand {
public:
  struct Change {
    std::string node, param;
    ParamValue before, after;
  };
  // Changes to one node, or to one parameter of several nodes (a multi-selection's edit).
  SetParamCommand(EditorModel& model, std::vector<Change> changes, int mergeSerial);
  void redo() override;
  void undo() override;
  int id() const override { return mergeSerial_ ? 1 : -1; }
  bool mergeWith(const QUndoCommand* other) override;

private:
  EditorModel& model_;
  std::vector<Change> changes_;
  int mergeSerial_;
};

class MoveNodesCommand : public QUndoCommand {
public:
  MoveNodesCommand(EditorModel& model, std::map<std::string, QPointF> from, std::map<std::string, QPointF> to);
  void redo() override;
  void undo() override;

private:
  void apply(const std::map<std::string, QPointF>& positions);
  EditorModel& model_;
  std::map<std::string, QPointF> from_, to_;
};

// A node renamed with everything that names it (graph_runtime/RenameNode.h).
class RenameNodeCommand : public QUndoCommand {
public:
  RenameNodeCommand(EditorModel& model, std::string from, std::string to);
  void redo() override;
  void undo() override;

private:
  void apply(const std::string& from, const std::string& to);
  EditorModel& model_;
  std::string from_, to_;
};

// Nodes bypassed or brought back together (graph_runtime/Bypass.h).
class SetBypassCommand : public QUndoCommand {
public:
  SetBypassCommand(EditorModel& model, std::set<std::string> ids, bool on);
  void redo() override;
  void undo() override;

private:
  void apply(bool on);
  EditorModel& model_;
  std::set<std::string> ids_;
  bool on_;
};

// A graph instance's contents replaced (an update to a newer preset, a Save
// As rebase): the values and links that still fit are kept; undo brings back
// the old contents with every value and link it had.
class SetInstanceCommand : public QUndoCommand {
public:
  SetInstanceCommand(EditorModel& model, std::string id, std::shared_ptr<const GraphInstance> after, const QString& label);
  void redo() override;
  void undo() override;

private:
  EditorModel& model_;
  std::string id_;
  std::shared_ptr<const GraphInstance> before_, after_;
  ParamSet params_;
  std::vector<Link> links_;  // into and out of the node, before
};

class SetMetadataCommand : public QUndoCommand {
public:
  SetMetadataCommand(EditorModel& model, nlohmann::json before, nlohmann::json after, const QString& label);
  void redo() override;
  void undo() override;

private:
  EditorModel& model_;
  nlohmann::json before_, after_;
};

}  // namespace skg
