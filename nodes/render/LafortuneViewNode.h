#pragma once
#include "graph_runtime/NodeType.h"
#include "preview/PreviewRenderer.h"

namespace skg {
// LafortuneView: the bump-mapped head rendered with the measured skin BRDF, headless.
NodeTypeInfo makeLafortuneViewNode();
// The renderer's settings from a LafortuneView node's parameters: the node's
// headless renders and the editor's live preview read them the same way.
PreviewSettings previewSettingsFromParams(const ParamSet& params);
}  // namespace skg
