#include "BuiltinNodes.h"

namespace skg {
void registerBuiltinNodes(NodeRegistry&) {}
}  // namespace skg
