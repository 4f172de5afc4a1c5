#include "TangentBake.h"

#include <cmath>

#include "MikkTSpace.h"
#include "common/Vectors.h"

namespace skg {
namespace {

// Twice the signed UV area below this (in UV units squared) is degenerate.
constexpr float kMinUvArea = 1e-12f;

TangentFramesData allocate(std::size_t n, const char* basis) {
  TangentFramesData f;
  f.basis = basis;
  f.dU.assign(n, glm::vec3(0));
  f.dV.assign(n, glm::vec3(0));
  f.normal.assign(n, glm::vec3(0));
  f.handedness.assign(n, 1.0f);
  return f;
}

}  // namespace

TangentFramesData bakePaperFrames(const MeshData& m) {
  const std::size_t n = m.positions.size();
  TangentFramesData f = allocate(n, "paper");
  for (const glm::uvec3& t : m.triangles) {
    const glm::vec3 p0 = m.positions[t.x], p1 = m.positions[t.y], p2 = m.positions[t.z];
    const glm::vec2 t0 = m.uvs[t.x], t1 = m.uvs[t.y], t2 = m.uvs[t.z];
    const float du1 = t1.x - t0.x, dv1 = t1.y - t0.y, du2 = t2.x - t0.x, dv2 = t2.y - t0.y;
    // A (the same for all three axes): the UV-plane component of e1 x e2.
    const float A = du1 * dv2 - dv1 * du2;
    if (!(std::abs(A) > kMinUvArea)) continue;
    glm::vec3 dU, dV;
    for (int a = 0; a < 3; ++a) {
      const float d1 = p1[a] - p0[a], d2 = p2[a] - p0[a];
      // e1 = (d1, du1, dv1), e2 = (d2, du2, dv2); e1 x e2 = (A, B, C).
      const float B = dv1 * d2 - d1 * dv2;
      const float C = d1 * du2 - du1 * d2;
      dU[a] = -B / A;
      dV[a] = -C / A;
    }
    const glm::vec3 nuv = glm::cross(dU, dV);
    for (unsigned v : {t.x, t.y, t.z}) {
      f.dU[v] += dU;
      f.dV[v] += dV;
      f.normal[v] += nuv;
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 N = safeNormalize(m.normals[v], glm::vec3(0, 0, 1));
    glm::vec3 nuv = safeNormalize(f.normal[v], N);
    const float hand = glm::dot(nuv, N) < 0.0f ? -1.0f : 1.0f;
    f.normal[v] = nuv * hand;
    f.handedness[v] = hand;
    const glm::vec3 fallbackU = orthogonalTo(f.normal[v]);
    f.dU[v] = safeNormalize(f.dU[v], fallbackU);
    f.dV[v] = safeNormalize(f.dV[v], glm::cross(f.normal[v], f.dU[v]) * hand);
  }
  return f;
}

TangentFramesData bakeStandardFrames(const MeshData& m) {
  const std::size_t n = m.positions.size();
  TangentFramesData f = allocate(n, "standard");
  for (const glm::uvec3& t : m.triangles) {
    const glm::vec3 e1 = m.positions[t.y] - m.positions[t.x], e2 = m.positions[t.z] - m.positions[t.x];
    const glm::vec2 t0 = m.uvs[t.x], t1 = m.uvs[t.y], t2 = m.uvs[t.z];
    const float du1 = t1.x - t0.x, dv1 = t1.y - t0.y, du2 = t2.x - t0.x, dv2 = t2.y - t0.y;
    const float A = du1 * dv2 - dv1 * du2;
    if (!(std::abs(A) > kMinUvArea)) continue;
    // Unnormalised, so each triangle weighs by its area in 3-D over its UV area.
    const glm::vec3 T = (e1 * dv2 - e2 * dv1) / A;
    const glm::vec3 Bt = (e2 * du1 - e1 * du2) / A;
    for (unsigned v : {t.x, t.y, t.z}) {
      f.dU[v] += T;
      f.dV[v] += Bt;
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 N = safeNormalize(m.normals[v], glm::vec3(0, 0, 1));
    glm::vec3 T = f.dU[v] - N * glm::dot(N, f.dU[v]);
    T = safeNormalize(T, orthogonalTo(N));
    const float hand = glm::dot(glm::cross(N, T), f.dV[v]) < 0.0f ? -1.0f : 1.0f;
    f.dU[v] = T;
    f.dV[v] = glm::cross(N, T) * hand;
    f.normal[v] = N;
    f.handedness[v] = hand;
  }
  return f;
}

TangentFramesData framesOf(const TangentMesh& t) {
  TangentFramesData f = allocate(t.mesh.positions.size(), "mikktspace");
  for (std::size_t v = 0; v < t.tangents.size(); ++v) {
    const glm::vec3 N = safeNormalize(t.mesh.normals[v], glm::vec3(0, 0, 1)), T(t.tangents[v]);
    f.dU[v] = T;
    f.dV[v] = glm::cross(N, T) * t.tangents[v].w;
    f.normal[v] = N;
    f.handedness[v] = t.tangents[v].w;
  }
  return f;
}

TangentFramesData bakeMikkTSpaceFrames(const MeshData& mesh, MeshData& split) {
  TangentMesh t = withMikkTSpaceTangents(mesh);
  TangentFramesData f = framesOf(t);
  split = std::move(t.mesh);
  return f;
}

}  // namespace skg
