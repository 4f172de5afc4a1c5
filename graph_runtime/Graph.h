#pragma once
// The graph a user edits: nodes with parameter values, and typed links.
// Every edit is validated here (unknown types, ports or parameters, type
// mismatches, cycles, out-of-range values), so an invalid graph cannot be
// built through this API, and reported to observers (the editor's model, the
// session that marks results dirty). A Graph computes nothing.

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "NodeRegistry.h"
#include "Parameter.h"

namespace skg {

struct Link {
  std::string fromNode, fromPort;
  std::string toNode, toPort;
  std::string key;  // multi-inputs only: which entry this link feeds (e.g. a region name)
  friend bool operator==(const Link&, const Link&) = default;
};

struct GraphInstance;

struct GraphNode {
  std::string id;
  const NodeTypeInfo* type = nullptr;  // the registry's, or ownType's
  // A graph instance (GraphInstance.h): its contents, and the type made from
  // its named ports and exposed parameters. Null for a node of a registry type.
  std::shared_ptr<const GraphInstance> instance;
  std::shared_ptr<const NodeTypeInfo> ownType;  // keeps `type` alive when it is not the registry's
  ParamSet params;          // every declared parameter, always valid
  std::vector<Link> inputs; // links into this node, in insertion order
  nlohmann::json ui = nlohmann::json::object();  // editor state (position, colour...), preserved, never interpreted
  bool bypassed = false;    // passes inputs through instead of computing (Bypass.h)
};

// Receives every edit after it has been applied.
class GraphObserver {
public:
  virtual ~GraphObserver() = default;
  virtual void nodeAdded(const std::string& /*id*/) {}
  virtual void nodeRemoved(const std::string& /*id*/) {}
  virtual void linkAdded(const Link&) {}
  virtual void linkRemoved(const Link&) {}
  virtual void paramChanged(const std::string& /*node*/, const std::string& /*param*/) {}
  virtual void uiChanged(const std::string& /*node*/) {}
  virtual void bypassChanged(const std::string& /*node*/) {}
  // The nodes whose results an edit invalidated: the edited node and everything downstream.
  virtual void dirtied(const std::set<std::string>& /*ids*/) {}
};

class Graph {
public:
  explicit Graph(const NodeRegistry& registry) : registry_(&registry) {}
  // Copies are snapshots for background cooks: they do not inherit observers.
  Graph(const Graph& other)
      : metadata(other.metadata), baseDir(other.baseDir), registry_(other.registry_), nodes_(other.nodes_) {}
  Graph& operator=(const Graph& other);

  const NodeRegistry& registry() const { return *registry_; }

  // Adds a node with default parameters. An empty id picks a fresh one from
  // the type name. Ids use letters, digits, '_' and '-'.
  std::string addNode(const std::string& type, std::string id = {});
  // Adds a graph instance (GraphInstance.h) with its exposed parameters at
  // their defaults. An empty id picks a fresh one from the preset's name.
  std::string addInstance(std::shared_ptr<const GraphInstance> instance, std::string id = {});
  // A node of the same type as `like` (a registry type or the same instance), with default parameters.
  std::string addNodeLike(const GraphNode& like, std::string id = {});
  void removeNode(const std::string& id);
  void renameNode(const std::string& id, const std::string& newId);

  // Connects an output to an input. A single input already linked is
  // re-linked (as in every node editor); a multi-input adds an entry under
  // `key` (default: the source node's id). Refused with a GraphError naming
  // both ports when types differ or the link would close a cycle.
  void connect(const std::string& fromNode, const std::string& fromPort, const std::string& toNode,
               const std::string& toPort, std::string key = {});
  // "node.port" forms, as in graph files.
  void connect(const std::string& from, const std::string& to, std::string key = {});
  void disconnect(const std::string& toNode, const std::string& toPort, const std::string& key = {});
  // Loading many links at once (graph files): between these two calls connect()
  // checks each link as usual but skips its cycle walk, which costs a pass
  // over the whole graph per link (a 20,000-node file took minutes); the end
  // checks the whole graph once, in O(nodes + links), and throws a GraphError
  // naming a node on a cycle.
  void beginBulkLinks() { bulkLinks_ = true; }
  void endBulkLinks();
  // Why connecting would be refused, or empty when it is allowed (the editor dims ports with this).
  std::string checkConnect(const std::string& fromNode, const std::string& fromPort, const std::string& toNode,
                           const std::string& toPort, const std::string& key = {}) const;

  void setParam(const std::string& node, const std::string& param, const ParamValue& value);
  void setParamJson(const std::string& node, const std::string& param, const nlohmann::json& value);
  void setParamText(const std::string& node, const std::string& param, const std::string& text);
  void resetParam(const std::string& node, const std::string& param);
  void setUi(const std::string& node, nlohmann::json ui);
  // Bypasses a node or brings it back (Bypass.h); a GraphError says why a type cannot be bypassed.
  void setBypassed(const std::string& node, bool on);

  bool hasNode(const std::string& id) const { return nodes_.count(id) != 0; }
  const GraphNode& node(const std::string& id) const;  // throws GraphError naming the id
  const std::map<std::string, GraphNode>& nodes() const { return nodes_; }
  std::vector<Link> links() const;
  std::set<std::string> downstream(const std::string& id) const;  // includes id
  // Everything a cook of `ids` reads: the ids (those that exist) and all upstream of them.
  std::set<std::string> upstream(const std::vector<std::string>& ids) const;
  std::vector<std::string> sinks() const;
  // Problems that stop a cook but are allowed while editing: required inputs
  // not connected. One message per problem, each naming node and port.
  std::vector<std::string> validate() const;
  // The same, for the given nodes only (those a cook will actually visit).
  std::vector<std::string> validate(const std::set<std::string>& only) const;

  nlohmann::json metadata = nlohmann::json::object();  // name, description, preset data: preserved
  // Relative file parameters resolve against this folder: the graph file's
  // folder once loaded or saved, else the working directory.
  std::filesystem::path baseDir;

  void addObserver(GraphObserver* o) { observers_.push_back(o); }
  void removeObserver(GraphObserver* o);

private:
  GraphNode& mutableNode(const std::string& id);
  const ParamSpec& paramSpec(const GraphNode& n, const std::string& param) const;
  void notifyDirty(const std::string& id);
  template <class F>
  void notify(F&& f) {
    for (GraphObserver* o : observers_) f(*o);
  }

  std::string addTypedNode(GraphNode n, const std::string& stem, std::string id);
  friend class InstanceFlattener;  // builds flattened graphs, whose inner ids hold '/'

  const NodeRegistry* registry_;
  std::map<std::string, GraphNode> nodes_;
  std::vector<GraphObserver*> observers_;
  bool bulkLinks_ = false;
};

// "node.port" -> {node, port}; throws GraphError when malformed.
std::pair<std::string, std::string> splitEndpoint(const std::string& endpoint);
bool isValidNodeId(const std::string& id);

}  // namespace skg
