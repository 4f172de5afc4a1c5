#include "Proxy.h"

#include "GraphInstance.h"

#include <cmath>
#include <stdexcept>

namespace skg {

ParamValue scaleResolution(const ParamSpec& spec, const ParamValue& value, double scale) {
  auto clampToSpec = [&](double v) {
    if (spec.min) v = std::max(v, *spec.min);
    if (spec.max) v = std::min(v, *spec.max);
    return v;
  };
  if (const auto* i = std::get_if<std::int64_t>(&value))
    return ParamValue(static_cast<std::int64_t>(clampToSpec(std::round(double(*i) * scale))));
  if (const auto* d = std::get_if<double>(&value)) return ParamValue(clampToSpec(*d * scale));
  return value;
}

Graph proxyGraph(const Graph& graph, double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) throw std::invalid_argument("a proxy scale must be in (0, 1]");
  if (scale == 1.0) return graph;
  // Instances are expanded first, so the sizes inside them scale too.
  Graph proxy = flattenInstances(graph);
  const Graph full = proxy;
  for (const auto& [id, node] : full.nodes())
    for (const ParamSpec& spec : node.type->params)
      if (spec.resolution) proxy.setParam(id, spec.name, scaleResolution(spec, *node.params.find(spec.name), scale));
  return proxy;
}

}  // namespace skg
