#include "BuiltinNodes.h"

#include "LoadImageNode.h"
#include "LoadNormalMapNode.h"
#include "SaveImageNode.h"

namespace skg {

void registerBuiltinNodes(NodeRegistry& registry) {
  registry.add(makeLoadImageNode());
  registry.add(makeLoadNormalMapNode());
  registry.add(makeSaveImageNode());
}

}  // namespace skg
