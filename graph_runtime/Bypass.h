#pragma once
// Bypassing a node (Houdini's bypass flag, Nuke's disable, Gaffer's
// "enabled" plug with its corresponding input): a bypassed node computes
// nothing and passes an input through to each output instead, so an artist
// can see the graph without it and switch it back on without losing its
// settings. Each output takes the first input port, in declaration order,
// that accepts the output's type (the first link of a multi-input). A
// bypassed sink writes nothing. A type with an output no input can feed
// (PhotometricStereo: photographs in, normals out) cannot be bypassed.
//
// Identity: a bypassed node's hash covers its type, the bypass and its
// passed-through inputs' hashes, not its parameters (they do nothing while
// bypassed: editing them recomputes nothing downstream), and its other inputs
// are not cooked at all.

#include <string>
#include <vector>

#include "NodeType.h"

namespace skg {

// For each output of the type, the input port passed through to it, or "" when none can be.
std::vector<std::string> bypassInputs(const NodeTypeInfo& type);
// Why the type cannot be bypassed ("" when it can): names the output no input can feed.
std::string whyCannotBypass(const NodeTypeInfo& type);

}  // namespace skg
