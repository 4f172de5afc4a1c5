#include "GraphInstance.h"

#include <algorithm>
#include <set>

#include "Errors.h"
#include "FileReferences.h"
#include "GraphFile.h"
#include "Hash.h"

namespace skg {

namespace {

void checkPortName(const std::string& name, const std::string& what, const std::string& source) {
  if (!isValidNodeId(name)) throw GraphError(source + ": " + what + " '" + name + "' is not a valid name: use letters, digits, '_' and '-'");
}

InputPortSpec instanceInput(const Graph& contents, const PresetInput& in) {
  const InputPortSpec& inner = *contents.node(in.node).type->findInput(in.port);
  InputPortSpec port = inner;
  port.name = in.name;
  // Contents that feed the port themselves (a default source) need nothing from the host.
  const auto& links = contents.node(in.node).inputs;
  if (std::any_of(links.begin(), links.end(), [&](const Link& l) { return l.toPort == in.port; })) port.required = false;
  port.doc = "to " + in.node + "." + in.port + (inner.doc.empty() ? "" : ": " + inner.doc);
  return port;
}

ParamSpec instanceParam(const Graph& contents, const ExposedParam& e) {
  const auto& [node, param] = e.targets.front();
  const GraphNode& n = contents.node(node);
  ParamSpec spec = *n.type->findParam(param);
  spec.name = e.name;
  spec.label = e.label;
  if (!e.doc.empty()) spec.doc = e.doc;
  spec.group.clear();
  spec.whenParam.clear();  // the rule names a parameter of the inner node, not of the instance
  spec.whenValues.clear();
  if (e.min) spec.min = spec.min ? std::max(*spec.min, *e.min) : *e.min;
  if (e.max) spec.max = spec.max ? std::min(*spec.max, *e.max) : *e.max;
  spec.defaultValue = *n.params.find(param);
  return spec;
}

}  // namespace

GraphInstancePtr makeGraphInstance(Graph contents, std::string preset, int revision, std::string sourceHash,
                                   const std::string& source) {
  auto inst = std::make_shared<GraphInstance>(std::move(contents));
  inst->preset = std::move(preset);
  inst->revision = revision;
  inst->sourceHash = std::move(sourceHash);
  inst->info = presetInfo(inst->contents, source);
  const Graph& g = inst->contents;
  if (inst->info.outputs.empty())
    throw GraphError(source + ": a graph placed as an instance names at least one output (metadata.outputs)");
  NodeTypeInfo& t = inst->type;
  t.name = inst->preset;
  t.category = "Instance";
  t.doc = g.metadata.contains("description") && g.metadata["description"].is_string() ? g.metadata["description"].get<std::string>()
                                                                                         : "an instance of the graph '" + inst->preset + "'";
  std::set<std::string> names;
  for (const PresetInput& in : inst->info.inputs) {
    checkPortName(in.name, "input", source);
    if (!names.insert(in.name).second) throw GraphError(source + ": two named inputs or outputs are called '" + in.name + "'");
    t.inputs.push_back(instanceInput(g, in));
  }
  for (const PresetOutput& out : inst->info.outputs) {
    checkPortName(out.name, "output", source);
    if (!names.insert(out.name).second) throw GraphError(source + ": two named inputs or outputs are called '" + out.name + "'");
    const OutputPortSpec& inner = *g.node(out.node).type->findOutput(out.port);
    t.outputs.push_back({out.name, inner.type, "from " + out.node + "." + out.port + (inner.doc.empty() ? "" : ": " + inner.doc)});
  }
  // An instance holding an expensive node is one itself: a farm cook gives it a job of its own.
  t.farmJob = std::any_of(g.nodes().begin(), g.nodes().end(), [](const auto& kv) { return kv.second.type->farmJob && !kv.second.type->sink; });
  std::set<std::string> params;
  for (const ExposedParam& e : inst->info.exposed) {
    checkPortName(e.name, "exposed parameter", source);
    if (!params.insert(e.name).second) throw GraphError(source + ": two exposed parameters are called '" + e.name + "'");
    t.params.push_back(instanceParam(g, e));
  }
  // The boundary: one input per output, forwarded in order. Its name is the
  // same for every instance, so its hash is that of what it forwards.
  NodeTypeInfo& b = inst->boundary;
  b.name = "GraphInstanceOutputs";
  b.category = "Instance";
  b.doc = "the outputs of a flattened graph instance";
  b.forwardsInputs = true;
  for (const OutputPortSpec& o : t.outputs) {
    b.inputs.push_back({o.name, {o.type}, true, false, o.doc});
    b.outputs.push_back(o);
  }
  return inst;
}

std::string contentHashOf(const Graph& graph) {
  Hasher h;
  h.append(std::string_view(graphToJson(graph).dump()));
  return h.finish().hex();
}

int presetRevision(const Graph& preset, const std::string& source) {
  const auto it = preset.metadata.find("revision");
  if (it == preset.metadata.end()) return 1;
  if (!it->is_number_integer() || it->get<std::int64_t>() < 1 || it->get<std::int64_t>() > 1000000000)
    throw GraphError(source + ": metadata.revision must be a positive integer, not " + it->dump());
  return static_cast<int>(it->get<std::int64_t>());
}

GraphInstancePtr instanceFromFile(const std::filesystem::path& file, const NodeRegistry& registry, const std::filesystem::path& hostDir) {
  Graph preset = loadGraph(file, registry);
  const std::string hash = contentHashOf(preset);
  const int revision = presetRevision(preset, file.string());
  GraphInstancePtr placed = makeGraphInstance(preset, file.stem().string(), revision, hash, file.string());
  GraphInstancePtr rebased = rebasedInstance(*placed, preset.baseDir, hostDir);
  return rebased ? rebased : placed;
}

namespace {

GraphInstancePtr rebasedInstanceAt(const GraphInstance& instance, const std::filesystem::path& fromDir,
                                   const std::filesystem::path& toDir, int depth) {
  if (depth > kMaxInstanceDepth) throw GraphError("graph instances nested more than " + std::to_string(kMaxInstanceDepth) + " levels deep");
  Graph contents = instance.contents;
  contents.baseDir = fromDir;
  bool changed = !rebaseInputPaths(contents, toDir).empty();
  std::vector<std::pair<std::string, GraphInstancePtr>> inner;
  for (const auto& [id, n] : contents.nodes())
    if (n.instance)
      if (GraphInstancePtr r = rebasedInstanceAt(*n.instance, fromDir, toDir, depth + 1)) inner.emplace_back(id, std::move(r));
  for (auto& [id, r] : inner) replaceInstance(contents, id, std::move(r));
  changed = changed || !inner.empty();
  if (!changed) return nullptr;
  contents.baseDir = toDir;
  return makeGraphInstance(std::move(contents), instance.preset, instance.revision, instance.sourceHash, "graph instance '" + instance.preset + "'");
}

}  // namespace

GraphInstancePtr rebasedInstance(const GraphInstance& instance, const std::filesystem::path& fromDir, const std::filesystem::path& toDir) {
  return rebasedInstanceAt(instance, fromDir, toDir, 1);
}

std::vector<std::string> replaceInstance(Graph& graph, const std::string& id, GraphInstancePtr instance) {
  const GraphNode old = graph.node(id);
  if (!old.instance) throw GraphError("node '" + id + "' is not a graph instance");
  std::vector<Link> links = old.inputs;
  for (const auto& [other, n] : graph.nodes())
    for (const Link& l : n.inputs)
      if (l.fromNode == id) links.push_back(l);
  std::vector<std::string> lost;
  graph.removeNode(id);
  graph.addInstance(std::move(instance), id);
  graph.setUi(id, old.ui);
  for (const auto& [name, value] : old.params.values()) {
    // A value still at the old contents' default follows the new contents.
    if (const ParamSpec* was = old.type->findParam(name); was && was->defaultValue == value) continue;
    if (!graph.node(id).type->findParam(name)) {
      lost.push_back("parameter '" + name + "' is no longer exposed");
      continue;
    }
    try {
      graph.setParam(id, name, value);
    } catch (const GraphError& e) {
      lost.push_back(std::string("parameter '") + name + "' kept its new default: " + e.what());
    }
  }
  for (const Link& l : links) {
    try {
      graph.connect(l.fromNode, l.fromPort, l.toNode, l.toPort, l.key);
    } catch (const GraphError& e) {
      lost.push_back("link " + l.fromNode + "." + l.fromPort + " -> " + l.toNode + "." + l.toPort + " dropped: " + e.what());
    }
  }
  try {
    graph.setBypassed(id, old.bypassed);
  } catch (const GraphError& e) {
    lost.push_back(std::string("no longer bypassed: ") + e.what());
  }
  return lost;
}

bool hasInstances(const Graph& graph) {
  return std::any_of(graph.nodes().begin(), graph.nodes().end(), [](const auto& kv) { return kv.second.instance != nullptr; });
}

// Expands instances level by level: a worklist per level, never recursion.
class InstanceFlattener {
public:
  static Graph flatten(const Graph& graph) {
    Graph flat = graph;
    for (int level = 0; level <= kMaxInstanceDepth; ++level) {
      std::vector<std::string> instances;
      for (const auto& [id, n] : flat.nodes_)
        if (n.instance && !n.bypassed) instances.push_back(id);
      if (instances.empty()) return flat;
      for (const std::string& id : instances) expand(flat, id);
    }
    throw GraphError("graph instances nested more than " + std::to_string(kMaxInstanceDepth) + " levels deep");
  }

private:
  // A bypassed instance is kept as it is: the evaluator passes its inputs through.
  static void expand(Graph& flat, const std::string& id) {
    const GraphNode outer = flat.nodes_.at(id);
    const GraphInstance& inst = *outer.instance;
    const Graph& contents = inst.contents;
    std::vector<std::string> outputNodes;
    for (const PresetOutput& o : inst.info.outputs) outputNodes.push_back(o.node);
    const std::set<std::string> needed = contents.upstream(outputNodes);
    auto inner = [&](const std::string& n) { return id + "/" + n; };
    std::map<std::string, GraphNode> added;
    for (const std::string& n : needed) {
      GraphNode copy = contents.node(n);
      copy.id = inner(n);
      copy.ui = nlohmann::json::object();
      for (Link& l : copy.inputs) {
        l.fromNode = inner(l.fromNode);
        l.toNode = copy.id;
      }
      added.emplace(n, std::move(copy));
    }
    for (const ExposedParam& e : inst.info.exposed)
      for (const auto& [node, param] : e.targets)
        if (auto it = added.find(node); it != added.end()) it->second.params.set(param, *outer.params.find(e.name));
    for (const Link& l : outer.inputs) {
      const auto in = std::find_if(inst.info.inputs.begin(), inst.info.inputs.end(), [&](const PresetInput& i) { return i.name == l.toPort; });
      if (in == inst.info.inputs.end()) continue;
      const auto it = added.find(in->node);
      if (it == added.end()) continue;  // feeds nothing the outputs need
      auto& ins = it->second.inputs;
      const bool multi = it->second.type->findInput(in->port)->multi;
      ins.erase(std::remove_if(ins.begin(), ins.end(), [&](const Link& x) { return x.toPort == in->port && (!multi || x.key == l.key); }),
                ins.end());
      ins.push_back({l.fromNode, l.fromPort, it->second.id, in->port, multi ? l.key : std::string()});
    }
    GraphNode boundary;
    boundary.id = id;
    boundary.ownType = std::shared_ptr<const NodeTypeInfo>(outer.instance, &inst.boundary);
    boundary.type = boundary.ownType.get();
    boundary.bypassed = true;
    boundary.ui = outer.ui;
    for (const PresetOutput& o : inst.info.outputs) boundary.inputs.push_back({inner(o.node), o.port, id, o.name, ""});
    flat.nodes_[id] = std::move(boundary);
    for (auto& [n, node] : added) flat.nodes_.emplace(node.id, std::move(node));
  }
};

Graph flattenInstances(const Graph& graph) { return hasInstances(graph) ? InstanceFlattener::flatten(graph) : graph; }

const GraphNode* findNodeDeep(const Graph& graph, const std::string& id) {
  const Graph* g = &graph;
  std::string rest = id;
  for (int level = 0; level <= kMaxInstanceDepth; ++level) {
    const std::size_t slash = rest.find('/');
    const auto it = g->nodes().find(rest.substr(0, slash));
    if (it == g->nodes().end()) return nullptr;
    if (slash == std::string::npos) return &it->second;
    if (!it->second.instance) return nullptr;
    g = &it->second.instance->contents;
    rest = rest.substr(slash + 1);
  }
  return nullptr;
}

}  // namespace skg
