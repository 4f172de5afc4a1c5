#include "Bypass.h"

#include <algorithm>

namespace skg {

std::vector<std::string> bypassInputs(const NodeTypeInfo& type) {
  std::vector<std::string> ports;
  if (type.forwardsInputs) {
    for (const InputPortSpec& in : type.inputs) ports.push_back(in.name);
    return ports;
  }
  for (const OutputPortSpec& out : type.outputs) {
    std::string port;
    for (const InputPortSpec& in : type.inputs)
      if (std::find(in.accepts.begin(), in.accepts.end(), out.type) != in.accepts.end()) {
        port = in.name;
        break;
      }
    ports.push_back(port);
  }
  return ports;
}

std::string whyCannotBypass(const NodeTypeInfo& type) {
  const std::vector<std::string> ports = bypassInputs(type);
  for (std::size_t i = 0; i < ports.size(); ++i)
    if (ports[i].empty())
      return type.name + " cannot be bypassed: no input carries its output '" + type.outputs[i].name + "' (" +
             std::string(valueTypeName(type.outputs[i].type)) + ") to pass through";
  return {};
}

}  // namespace skg
