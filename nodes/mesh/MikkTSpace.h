#pragma once
// MikkTSpace tangents (Mikkelsen 2008, "Simulation of wrinkled surfaces
// revisited"): the tangent convention of Blender, Unreal, Unity, Substance,
// Marmoset, xNormal and glTF. A tangent-space normal map is only shaded as it
// was baked when the renderer's tangents and its per-pixel reconstruction
// are the baker's, so SkinGraph bakes and exports with these.
//
// Written from the published description:
// - per triangle, the tangent and bitangent directions dP/du, dP/dv (from the
//   edges and the UV deltas), and the orientation: the sign of the signed UV
//   area (mirrored UVs have it negative);
// - per corner, both are projected onto the plane of the corner's vertex
//   normal, normalised, and weighted by the corner's angle (measured in that
//   plane);
// - at a vertex, the corners whose triangles have the same orientation and
//   are connected around the vertex through shared edges form one group and
//   share one tangent (the normalised weighted sum). A vertex on a mirror
//   seam therefore gets two tangents, one per side;
// - triangles with zero UV or 3-D area add nothing; their corners take the
//   tangent of a group at their vertex (the largest), or any unit vector
//   orthogonal to the normal when there is none;
// - sign = +1 for orientation-preserving groups, -1 for mirrored ones: the
//   bitangent is sign * cross(N, T), toward +v of the v-up UVs.
// The renderer (and the baker) use the per-pixel interpolated, unnormalised
// T and N with B = sign * cross(N, T) and do not re-orthogonalise.
//
// Vertices are identified by index: MeshData's vertices are already unique
// per (position, normal, UV), which is what MikkTSpace welds by.

#include <vector>

#include <glm/glm.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

// One tangent per triangle corner (3 per triangle, in triangle order):
// xyz unit and orthogonal to the corner's normal, w = +-1.
std::vector<glm::vec4> mikkTSpaceCornerTangents(const MeshData& mesh);

// A mesh whose every vertex carries one MikkTSpace tangent, as glTF and
// vertex buffers need: a vertex whose corners got different tangents (a
// mirror seam) is split. sourceVertex maps each new vertex to the input's.
struct TangentMesh {
  MeshData mesh;
  std::vector<glm::vec4> tangents;
  std::vector<unsigned> sourceVertex;
};
TangentMesh weldCornerTangents(const MeshData& mesh, const std::vector<glm::vec4>& cornerTangents);
inline TangentMesh withMikkTSpaceTangents(const MeshData& mesh) { return weldCornerTangents(mesh, mikkTSpaceCornerTangents(mesh)); }

}  // namespace skg
