#pragma once
// Simplifying a closed manifold triangle mesh by edge collapses ordered by
// Garland and Heckbert's quadric error (1997): each vertex carries the sum of
// its triangles' plane quadrics (weighted by area); collapsing an edge moves
// its two ends to the midpoint, optionally pulled onto the true surface by the
// caller, at the cost of the summed quadric there. A collapse is refused when
// it would break the manifold (its ends share more than the two neighbours
// across it), turn a triangle over or past 60 degrees, or leave a sliver
// (quality 4 sqrt(3) area / sum of squared edges below 0.2).

#include <functional>

#include <glm/glm.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct DecimateOptions {
  std::size_t targetVertices = 0;  // stop at this many (or when no collapse is allowed)
  // Pulls a collapsed vertex onto the surface being approximated (may be empty).
  std::function<glm::dvec3(const glm::dvec3&)> project;
};

// Positions and triangles of `mesh` (normals and UVs are dropped: the caller
// recomputes them). Deterministic.
MeshData decimateMesh(const MeshData& mesh, const DecimateOptions& options);

}  // namespace skg
