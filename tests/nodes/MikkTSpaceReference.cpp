#include "MikkTSpaceReference.h"

#include <algorithm>
#include <cmath>

namespace skg::test {

MikkReference referenceMikkTangents(const MeshData& m) {
  const std::size_t nt = m.triangles.size();
  std::vector<glm::dvec3> dPdu(nt);
  std::vector<int> orient(nt, 0);  // 0: no UV area
  for (std::size_t f = 0; f < nt; ++f) {
    const glm::uvec3 t = m.triangles[f];
    const glm::dvec3 e1 = glm::dvec3(m.positions[t.y]) - glm::dvec3(m.positions[t.x]);
    const glm::dvec3 e2 = glm::dvec3(m.positions[t.z]) - glm::dvec3(m.positions[t.x]);
    const glm::dvec2 d1 = glm::dvec2(m.uvs[t.y]) - glm::dvec2(m.uvs[t.x]);
    const glm::dvec2 d2 = glm::dvec2(m.uvs[t.z]) - glm::dvec2(m.uvs[t.x]);
    // [e1 e2] = [dP/du dP/dv] [d1 d2]  =>  [dP/du dP/dv] = [e1 e2] [d1 d2]^-1
    const glm::dmat2 J(d1, d2);
    const double det = glm::determinant(J);
    if (std::abs(det) < 1e-14 || glm::length(glm::cross(e1, e2)) < 1e-20) continue;
    const glm::dmat2 inv = glm::inverse(J);
    dPdu[f] = e1 * inv[0][0] + e2 * inv[0][1];
    orient[f] = det > 0 ? 1 : -1;
  }
  std::vector<std::vector<unsigned>> cornersOf(m.positions.size());
  for (std::size_t f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) cornersOf[m.triangles[f][k]].push_back(static_cast<unsigned>(f * 3 + k));
  MikkReference r;
  r.tangent.resize(nt * 3);
  r.sign.resize(nt * 3);
  for (std::size_t v = 0; v < cornersOf.size(); ++v) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(m.normals[v]));
    glm::dvec3 sum[2] = {glm::dvec3(0), glm::dvec3(0)};  // mirrored, preserving
    for (unsigned c : cornersOf[v]) {
      const unsigned f = c / 3;
      if (!orient[f]) continue;
      const glm::uvec3 t = m.triangles[f];
      glm::dvec3 a = glm::dvec3(m.positions[t[(c + 1) % 3]]) - glm::dvec3(m.positions[v]);
      glm::dvec3 b = glm::dvec3(m.positions[t[(c + 2) % 3]]) - glm::dvec3(m.positions[v]);
      a = glm::normalize(a - n * glm::dot(n, a));
      b = glm::normalize(b - n * glm::dot(n, b));
      const double angle = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
      sum[orient[f] > 0] += glm::normalize(dPdu[f] - n * glm::dot(n, dPdu[f])) * angle;
    }
    for (unsigned c : cornersOf[v]) {
      const int o = orient[c / 3];
      r.sign[c] = o;
      r.tangent[c] = o ? glm::normalize(sum[o > 0]) : glm::dvec3(0);
    }
  }
  return r;
}

MikkAgreement compareMikk(const MeshData& m, const std::vector<glm::vec4>& ours) {
  const MikkReference ref = referenceMikkTangents(m);
  MikkAgreement a;
  std::size_t signsEqual = 0;
  for (std::size_t c = 0; c < ours.size(); ++c) {
    if (!ref.sign[c]) continue;  // corners of triangles without UV area: checked separately
    ++a.corners;
    a.mirrored += ref.sign[c] < 0;
    signsEqual += (ours[c].w > 0) == (ref.sign[c] > 0);
    const glm::dvec3 t{glm::vec3(ours[c])};
    const double deg = std::atan2(glm::length(glm::cross(t, ref.tangent[c])), glm::dot(t, ref.tangent[c])) * 180.0 / M_PI;
    a.meanAngleDeg += deg;
    a.maxAngleDeg = std::max(a.maxAngleDeg, deg);
  }
  a.meanAngleDeg /= double(std::max<std::size_t>(a.corners, 1));
  a.signAgreement = double(signsEqual) / double(std::max<std::size_t>(a.corners, 1));
  return a;
}

}  // namespace skg::test
