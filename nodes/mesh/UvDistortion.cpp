#include "UvDistortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace skg {

std::vector<TriangleDistortion> uvDistortion(const MeshData& mesh, cv::Size map, double unitMetres) {
  std::vector<TriangleDistortion> out(mesh.triangles.size());
  if (mesh.uvs.size() != mesh.positions.size()) return out;
  const double toCm = unitMetres * 100.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const glm::uvec3& t = mesh.triangles[i];
    const glm::dvec3 p0(mesh.positions[t.x]), e1 = glm::dvec3(mesh.positions[t.y]) - p0, e2 = glm::dvec3(mesh.positions[t.z]) - p0;
    // In texels: on a map that is not square, square texels are not square in UV.
    const glm::dvec2 texels(map.width, map.height);
    const glm::dvec2 q0 = glm::dvec2(mesh.uvs[t.x]) * texels, f1 = glm::dvec2(mesh.uvs[t.y]) * texels - q0, f2 = glm::dvec2(mesh.uvs[t.z]) * texels - q0;
    TriangleDistortion& d = out[i];
    d.surfaceCm2 = 0.5 * glm::length(glm::cross(e1, e2)) * toCm * toCm;
    const double det = f1.x * f2.y - f2.x * f1.y;
    d.uvArea = 0.5 * std::abs(det) / (texels.x * texels.y);
    if (std::abs(det) < 1e-12 || d.surfaceCm2 <= 0.0) {
      d.anisotropy = std::numeric_limits<double>::infinity();
      continue;
    }
    // J = [dP/du dP/dv] = [e1 e2] [f1 f2]^-1; its singular values from the 2x2 Gram matrix J^T J.
    const glm::dvec3 pu = (e1 * f2.y - e2 * f1.y) / det, pv = (e2 * f1.x - e1 * f2.x) / det;
    const double a = glm::dot(pu, pu), b = glm::dot(pu, pv), c = glm::dot(pv, pv);
    const double mean = 0.5 * (a + c), spread = std::sqrt(std::max(0.0, 0.25 * (a - c) * (a - c) + b * b));
    const double s1 = std::sqrt(mean + spread), s2 = std::sqrt(std::max(mean - spread, 0.0));
    d.anisotropy = s2 > 0.0 ? s1 / s2 : std::numeric_limits<double>::infinity();
    d.texelsPerCm2 = d.uvArea * double(map.width) * double(map.height) / d.surfaceCm2;
  }
  return out;
}

namespace {

// The value below which `q` of the total weight lies.
double weightedQuantile(std::vector<std::pair<double, double>>& valueWeight, double q) {
  if (valueWeight.empty()) return 0.0;
  std::sort(valueWeight.begin(), valueWeight.end());
  double total = 0.0;
  for (const auto& [v, w] : valueWeight) total += w;
  double acc = 0.0;
  for (const auto& [v, w] : valueWeight) {
    acc += w;
    if (acc >= q * total) return v;
  }
  return valueWeight.back().first;
}

}  // namespace

DistortionSummary summarizeDistortion(const std::vector<TriangleDistortion>& triangles, const std::function<bool(std::size_t)>& include) {
  DistortionSummary s;
  std::vector<std::pair<double, double>> anisotropy, density;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (include && !include(i)) continue;
    const TriangleDistortion& t = triangles[i];
    s.surfaceCm2 += t.surfaceCm2;
    s.uvArea += t.uvArea;
    ++s.triangles;
    anisotropy.emplace_back(t.anisotropy, t.surfaceCm2);
    density.emplace_back(t.texelsPerCm2, t.surfaceCm2);
  }
  s.anisotropyP50 = weightedQuantile(anisotropy, 0.5);
  s.anisotropyP95 = weightedQuantile(anisotropy, 0.95);
  s.densityP10 = weightedQuantile(density, 0.1);
  s.densityP50 = weightedQuantile(density, 0.5);
  s.densityP90 = weightedQuantile(density, 0.9);
  return s;
}

}  // namespace skg
