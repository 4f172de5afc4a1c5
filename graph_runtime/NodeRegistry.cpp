#include "NodeRegistry.h"

#include <set>
#include <stdexcept>

#include "Errors.h"

namespace skg {

void NodeRegistry::add(NodeTypeInfo info) {
  const std::string where = "node type '" + info.name + "': ";
  if (info.name.empty()) throw std::logic_error("a node type needs a name");
  if (types_.count(info.name)) throw std::logic_error(where + "registered twice");
  if (!info.kernel) throw std::logic_error(where + "has no kernel");
  if (info.version < 1) throw std::logic_error(where + "versions start at 1");
  std::set<std::string> names;
  for (const auto& p : info.inputs) {
    if (!names.insert(p.name).second) throw std::logic_error(where + "duplicate port '" + p.name + "'");
    if (p.accepts.empty()) throw std::logic_error(where + "input '" + p.name + "' accepts no type");
  }
  // An output may share its input's name (Flatten: normals -> normals): links
  // name outputs in "from" and inputs in "to", so they never clash.
  std::set<std::string> outputs;
  for (const auto& p : info.outputs)
    if (!outputs.insert(p.name).second) throw std::logic_error(where + "duplicate output '" + p.name + "'");
  std::set<std::string> params;
  for (const auto& p : info.params) {
    if (!params.insert(p.name).second) throw std::logic_error(where + "duplicate parameter '" + p.name + "'");
    try {
      if (!(p.type == ParamType::FilePath && std::get<std::string>(p.defaultValue).empty())) validateParam(p, p.defaultValue);
    } catch (const std::exception& e) {
      throw std::logic_error(where + "default of '" + p.name + "' is invalid: " + e.what());
    }
  }
  auto name = info.name;
  types_.emplace(std::move(name), std::make_shared<const NodeTypeInfo>(std::move(info)));
}

const NodeTypeInfo* NodeRegistry::find(const std::string& type) const {
  auto it = types_.find(type);
  return it == types_.end() ? nullptr : it->second.get();
}

const NodeTypeInfo& NodeRegistry::get(const std::string& type) const {
  if (const NodeTypeInfo* t = find(type)) return *t;
  throw GraphError("unknown node type '" + type + "'");
}

std::vector<std::string> NodeRegistry::typeNames() const {
  std::vector<std::string> names;
  for (const auto& [name, _] : types_) names.push_back(name);
  return names;
}

nlohmann::json NodeRegistry::describe() const {
  nlohmann::json all = nlohmann::json::array();
  for (const auto& [_, t] : types_) all.push_back(t->describe());
  return {{"format", "skingraph-node-types"}, {"types", all}};
}

}  // namespace skg
