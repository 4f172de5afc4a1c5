#pragma once
// An independent per-corner MikkTSpace computation for the tests (double
// precision, dP/du from the inverse of the UV Jacobian, corners grouped by
// vertex and orientation without looking at connectivity), and the agreement
// of nodes/mesh/MikkTSpace.h's tangents with it.
#include <vector>

#include <glm/glm.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg::test {

struct MikkReference {
  std::vector<glm::dvec3> tangent;  // per corner; zero where the triangle has no UV area
  std::vector<int> sign;            // +1, -1, or 0 (no UV area)
};
MikkReference referenceMikkTangents(const MeshData& mesh);

struct MikkAgreement {
  double meanAngleDeg = 0, maxAngleDeg = 0, signAgreement = 0;
  std::size_t corners = 0, mirrored = 0;
};
// cornerTangents: the tangents under test, one per corner (3 per triangle).
MikkAgreement compareMikk(const MeshData& mesh, const std::vector<glm::vec4>& cornerTangents);

}  // namespace skg::test
