#pragma once
// Per-vertex texture-space frames (Haro et al. 2001, equations 2-6), as plain
// functions on MeshData.

#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/TangentFramesValue.h"
#include "MikkTSpace.h"

namespace skg {

// The paper's basis. Per triangle and per axis a in {x, y, z}, the plane
// through (a_i, u_i, v_i) has normal (A, B_a, C_a) = e1 x e2, so a changes with
// u at -B_a/A and with v at -C_a/A: dU = dP/du and dV = dP/dv exactly (the
// printed factor in the paper does not survive analytic checks; see the
// design notes). A is twice the signed UV area: zero-area UV triangles are
// skipped, its sign marks mirrored UVs. dU, dV and N_uv = dU x dV are summed
// over a vertex's triangles and normalised; N_uv is turned to agree with the
// vertex normal, the turn recorded as handedness -1.
TangentFramesData bakePaperFrames(const MeshData& mesh);

// The standard (glTF / MikkTSpace-style) basis: per-triangle tangent and
// bitangent from the UV derivatives, accumulated per vertex, the tangent
// Gram-Schmidt orthonormalised against the vertex normal, the bitangent
// rebuilt as handedness x (N x T) with handedness = sign((N x T) . B).
TangentFramesData bakeStandardFrames(const MeshData& mesh);

// MikkTSpace (MikkTSpace.h), basis "mikktspace": per vertex dU = T,
// dV = sign x (N x T), normal = N and handedness = sign, on the mesh with
// the vertices whose corners got different tangents split; that mesh is
// returned in `split` (the frames match it, not `mesh`).
TangentFramesData bakeMikkTSpaceFrames(const MeshData& mesh, MeshData& split);
// The frames of a mesh that carries MikkTSpace tangents (basis "mikktspace").
TangentFramesData framesOf(const TangentMesh& mesh);

}  // namespace skg
