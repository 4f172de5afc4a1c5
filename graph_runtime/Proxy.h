#pragma once
// Proxy cooks: the same graph at a fraction of its resolution, for a quick
// first picture (the editor's thumbnails and preview, `skingraph-cook
// --proxy`). Every parameter declared a resolution (ParamSpec::resolution:
// output sizes, patch sides, margins, curve wavelengths, exemplar scales) is
// multiplied by the scale and kept within its range; nothing else changes,
// so the proxy is an ordinary graph with its own content hashes and cache
// entries, and the full-resolution results are unaffected.

#include "Graph.h"

namespace skg {

// A resolution value scaled (Int: rounded; both clamped to the spec's range).
ParamValue scaleResolution(const ParamSpec& spec, const ParamValue& value, double scale);
// A copy of `graph` with every resolution parameter scaled; scale in (0, 1].
Graph proxyGraph(const Graph& graph, double scale);

}  // namespace skg
