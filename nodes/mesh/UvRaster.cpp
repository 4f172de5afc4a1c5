#include "UvRaster.h"

#include <algorithm>
#include <cmath>

#include "nodes/common/Parallel.h"

namespace skg {

cv::Mat rasterizeSurfacePositions(const MeshData& mesh, cv::Size size) {
  cv::Mat out(size, CV_32FC4, cv::Scalar::all(0));
  if (mesh.uvs.size() != mesh.positions.size() || size.area() == 0) return out;
  // Triangles binned by bands of rows, so that each band is written by one stripe.
  constexpr int kBand = 16;
  const int bands = (size.height + kBand - 1) / kBand;
  std::vector<std::vector<unsigned>> inBand(bands);
  auto texel = [&](const glm::vec2& uv) { return glm::dvec2(double(uv.x) * size.width - 0.5, (1.0 - double(uv.y)) * size.height - 0.5); };
  for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3& tri = mesh.triangles[t];
    const double y0 = std::min({texel(mesh.uvs[tri.x]).y, texel(mesh.uvs[tri.y]).y, texel(mesh.uvs[tri.z]).y});
    const double y1 = std::max({texel(mesh.uvs[tri.x]).y, texel(mesh.uvs[tri.y]).y, texel(mesh.uvs[tri.z]).y});
    const int b0 = std::clamp(int(std::floor(y0)) / kBand, 0, bands - 1), b1 = std::clamp(int(std::ceil(y1)) / kBand, 0, bands - 1);
    for (int b = b0; b <= b1; ++b) inBand[b].push_back(t);
  }
  parallelFor(cv::Range(0, bands), [&](const cv::Range& r) {
    for (int b = r.start; b < r.end; ++b) {
      const int rowLo = b * kBand, rowHi = std::min(size.height, rowLo + kBand);
      for (unsigned t : inBand[b]) {
        const glm::uvec3& tri = mesh.triangles[t];
        const glm::dvec2 a = texel(mesh.uvs[tri.x]), p = texel(mesh.uvs[tri.y]), q = texel(mesh.uvs[tri.z]);
        const double det = (p.x - a.x) * (q.y - a.y) - (q.x - a.x) * (p.y - a.y);
        if (std::abs(det) < 1e-12) continue;
        const int x0 = std::max(0, int(std::ceil(std::min({a.x, p.x, q.x})))), x1 = std::min(size.width - 1, int(std::floor(std::max({a.x, p.x, q.x}))));
        const int y0 = std::max(rowLo, int(std::ceil(std::min({a.y, p.y, q.y})))), y1 = std::min(rowHi - 1, int(std::floor(std::max({a.y, p.y, q.y}))));
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const double s = ((x - a.x) * (q.y - a.y) - (q.x - a.x) * (y - a.y)) / det;
            const double u = ((p.x - a.x) * (y - a.y) - (x - a.x) * (p.y - a.y)) / det;
            constexpr double e = -1e-9;
            if (s < e || u < e || s + u > 1 - e) continue;
            const glm::vec3 pos = mesh.positions[tri.x] * float(1 - s - u) + mesh.positions[tri.y] * float(s) + mesh.positions[tri.z] * float(u);
            out.at<cv::Vec4f>(y, x) = cv::Vec4f(pos.x, pos.y, pos.z, 1.0f);
          }
      }
    }
  });
  return out;
}

}  // namespace skg
