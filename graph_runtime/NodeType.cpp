#include "NodeType.h"

namespace skg {

const InputPortSpec* NodeTypeInfo::findInput(const std::string& port) const {
  for (const auto& p : inputs)
    if (p.name == port) return &p;
  return nullptr;
}

const OutputPortSpec* NodeTypeInfo::findOutput(const std::string& port) const {
  for (const auto& p : outputs)
    if (p.name == port) return &p;
  return nullptr;
}

const ParamSpec* NodeTypeInfo::findParam(const std::string& param) const {
  for (const auto& p : params)
    if (p.name == param) return &p;
  return nullptr;
}

nlohmann::json NodeTypeInfo::describe() const {
  using nlohmann::json;
  json ins = json::array();
  for (const auto& p : inputs) {
    json types = json::array();
    for (ValueType t : p.accepts) types.push_back(valueTypeName(t));
    ins.push_back({{"name", p.name}, {"types", types}, {"required", p.required}, {"multi", p.multi}, {"doc", p.doc}});
  }
  json outs = json::array();
  for (const auto& p : outputs) outs.push_back({{"name", p.name}, {"type", valueTypeName(p.type)}, {"doc", p.doc}});
  json ps = json::array();
  for (const auto& p : params) ps.push_back(describeParamSpec(p));
  return {{"name", name}, {"version", version}, {"category", category}, {"doc", doc}, {"sink", sink},
          {"inputs", ins}, {"outputs", outs}, {"params", ps}};
}

}  // namespace skg
