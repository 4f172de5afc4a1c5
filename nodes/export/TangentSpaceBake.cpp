#include "TangentSpaceBake.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>

#include "common/Dilate.h"
#include "common/NormalMaps.h"
#include "common/Vectors.h"
#include "graph_runtime/TileGrid.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr int kBandRows = 16;

glm::vec3 sampleBilinear(const cv::Mat& map, float u, float v) {
  const float x = u * map.cols - 0.5f, y = (1.0f - v) * map.rows - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  auto at = [&map](int col, int row) {
    const cv::Vec3f& p = map.at<cv::Vec3f>(std::clamp(row, 0, map.rows - 1), std::clamp(col, 0, map.cols - 1));
    return glm::vec3(p[0], p[1], p[2]);
  };
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const glm::vec3 top = glm::mix(at(x0, y0), at(x0 + 1, y0), ax), bottom = glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax);
  return glm::mix(top, bottom, ay);
}

// The bake's guard against a zero vector (its frame sums are of order 1).
constexpr float kMinLength = 1e-12f;

// out and coverage hold the window `clip` of a map of `map` texels (their
// row 0, column 0 is the clip's corner).
struct BakeContext {
  const TangentMesh& mesh;
  const TangentFramesData& paper;
  const cv::Mat& detail;
  mutable cv::Mat out;  // headers: writing through them writes the map's pixels
  mutable cv::Mat coverage;
  cv::Size map;
  cv::Rect clip;
};

// The texels a triangle's UV footprint can cover (centres inside its box).
cv::Rect triangleBox(const TangentMesh& mesh, std::size_t f, cv::Size map) {
  const glm::uvec3 tri = mesh.mesh.triangles[f];
  float xs[3], ys[3];
  for (int k = 0; k < 3; ++k) {
    const glm::vec2 uv = mesh.mesh.uvs[tri[k]];
    xs[k] = uv.x * map.width - 0.5f;
    ys[k] = (1.0f - uv.y) * map.height - 0.5f;
  }
  const int x0 = static_cast<int>(std::ceil(std::min({xs[0], xs[1], xs[2]}))), x1 = static_cast<int>(std::floor(std::max({xs[0], xs[1], xs[2]})));
  const int y0 = static_cast<int>(std::ceil(std::min({ys[0], ys[1], ys[2]}))), y1 = static_cast<int>(std::floor(std::max({ys[0], ys[1], ys[2]})));
  if (!(x1 >= x0 && y1 >= y0)) return {};
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

// One triangle's texels inside the context's clip.
void rasterise(const BakeContext& c, std::size_t f) {
  const glm::uvec3 tri = c.mesh.mesh.triangles[f];
  const int W = c.map.width, H = c.map.height;
  glm::vec2 p[3];
  for (int k = 0; k < 3; ++k) {
    const glm::vec2 uv = c.mesh.mesh.uvs[tri[k]];
    p[k] = {uv.x * W - 0.5f, (1.0f - uv.y) * H - 0.5f};
  }
  const float area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
  if (!(std::abs(area) > 1e-12f)) return;
  const int x0 = std::max(c.clip.x, static_cast<int>(std::ceil(std::min({p[0].x, p[1].x, p[2].x}))));
  const int x1 = std::min(c.clip.x + c.clip.width - 1, static_cast<int>(std::floor(std::max({p[0].x, p[1].x, p[2].x}))));
  const int y0 = std::max(c.clip.y, static_cast<int>(std::ceil(std::min({p[0].y, p[1].y, p[2].y}))));
  const int y1 = std::min(c.clip.y + c.clip.height - 1, static_cast<int>(std::floor(std::max({p[0].y, p[1].y, p[2].y}))));
  glm::vec3 dU[3], dV[3], Nuv[3], T[3], N[3];
  float sign = 0;
  for (int k = 0; k < 3; ++k) {
    const unsigned src = c.mesh.sourceVertex[tri[k]];
    dU[k] = c.paper.dU[src];
    dV[k] = c.paper.dV[src];
    Nuv[k] = c.paper.normal[src];
    T[k] = glm::vec3(c.mesh.tangents[tri[k]]);
    N[k] = c.mesh.mesh.normals[tri[k]];
    sign += c.mesh.tangents[tri[k]].w;
  }
  sign = sign < 0 ? -1.0f : 1.0f;
  for (int y = y0; y <= y1; ++y) {
    cv::Vec3f* row = c.out.ptr<cv::Vec3f>(y - c.clip.y) - c.clip.x;
    std::uint8_t* cov = c.coverage.ptr<std::uint8_t>(y - c.clip.y) - c.clip.x;
    for (int x = x0; x <= x1; ++x) {
      const glm::vec2 q{static_cast<float>(x), static_cast<float>(y)};
      auto edge = [&q](const glm::vec2& a, const glm::vec2& b) { return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x); };
      const float w0 = edge(p[1], p[2]) / area, w1 = edge(p[2], p[0]) / area, w2 = edge(p[0], p[1]) / area;
      constexpr float kEps = -1e-5f;
      if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
      const glm::vec2 uv = w0 * c.mesh.mesh.uvs[tri.x] + w1 * c.mesh.mesh.uvs[tri.y] + w2 * c.mesh.mesh.uvs[tri.z];
      const glm::vec3 t = sampleBilinear(c.detail, uv.x, uv.y);
      const glm::vec3 paper = t.x * (w0 * dU[0] + w1 * dU[1] + w2 * dU[2]) + t.y * (w0 * dV[0] + w1 * dV[1] + w2 * dV[2]) +
                              t.z * (w0 * Nuv[0] + w1 * Nuv[1] + w2 * Nuv[2]);
      const glm::vec3 world = safeNormalize(paper, glm::vec3(0, 0, 1), kMinLength);
      const glm::vec3 Ti = w0 * T[0] + w1 * T[1] + w2 * T[2], Ni = w0 * N[0] + w1 * N[1] + w2 * N[2];
      const glm::vec3 Bi = sign * glm::cross(Ni, Ti);
      const glm::mat3 M(Ti, Bi, Ni);
      const float det = glm::determinant(M);
      glm::vec3 s(0, 0, 1);
      if (std::abs(det) > 1e-12f && std::isfinite(det)) s = safeNormalize(glm::inverse(M) * world, s, kMinLength);
      row[x] = cv::Vec3f(s.x, s.y, s.z);
      cov[x] = 255;
    }
  }
}

}  // namespace

void dilateNormals(cv::Mat& normals, cv::Mat& coverage, int rings) {
  growCoverage<cv::Vec3f, cv::Vec3f>(
      normals, coverage, rings, 128, [](cv::Vec3f& sum, const cv::Vec3f& n) { sum += n; }, [](const cv::Vec3f& sum, int) { return unitNormal(sum); });
}

TangentSpaceBakeResult bakeTangentSpaceNormals(const TangentMesh& mesh, const TangentFramesData& paper, const cv::Mat& detail,
                                               const TangentSpaceBakeOptions& o) {
  if (detail.empty() || detail.type() != CV_32FC3) throw std::invalid_argument("the detail map must be unit normals (float32 xyz)");
  if (mesh.tangents.size() != mesh.mesh.positions.size() || mesh.sourceVertex.size() != mesh.mesh.positions.size())
    throw std::invalid_argument("the mesh's tangents do not match its vertices");
  for (unsigned src : mesh.sourceVertex)
    if (src >= paper.dU.size() || src >= paper.dV.size() || src >= paper.normal.size())
      throw std::invalid_argument("the paper frames have " + std::to_string(paper.dU.size()) + " vertices, fewer than the mesh's source");
  const int W = o.width > 0 ? o.width : detail.cols, H = o.height > 0 ? o.height : detail.rows;
  TangentSpaceBakeResult r;
  r.normals = cv::Mat(H, W, CV_32FC3, cv::Scalar(0, 0, 1));
  r.coverage = cv::Mat::zeros(H, W, CV_8UC1);
  const int bands = (H + kBandRows - 1) / kBandRows;
  std::vector<std::vector<std::uint32_t>> inBand(bands);
  for (std::size_t f = 0; f < mesh.mesh.triangles.size(); ++f) {
    float lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < 3; ++k) {
      const float y = (1.0f - mesh.mesh.uvs[mesh.mesh.triangles[f][k]].y) * H - 0.5f;
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    const int b0 = std::max(0, static_cast<int>(std::ceil(lo)) / kBandRows), b1 = std::min(bands - 1, static_cast<int>(std::floor(hi)) / kBandRows);
    if (!(hi >= 0 && lo <= H - 1)) continue;
    for (int b = b0; b <= b1; ++b) inBand[b].push_back(static_cast<std::uint32_t>(f));
  }
  skg::parallelFor(cv::Range(0, bands), [&](const cv::Range& range) {
    for (int b = range.start; b < range.end; ++b) {
      const cv::Rect clip(0, b * kBandRows, W, std::min(H, (b + 1) * kBandRows) - b * kBandRows);
      const BakeContext ctx{mesh, paper, detail, r.normals(clip), r.coverage(clip), {W, H}, clip};
      for (std::uint32_t f : inBand[b]) rasterise(ctx, f);
    }
  });
  dilateNormals(r.normals, r.coverage, o.padding);
  return r;
}

int bakeTileHalo(const TangentSpaceBakeOptions& options) { return options.padding + 2; }

std::vector<std::vector<std::uint32_t>> trianglesByTile(const TangentMesh& mesh, cv::Size map, int tile, int halo) {
  const TileGrid grid{map, tile};
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(grid.count()));
  for (std::size_t f = 0; f < mesh.mesh.triangles.size(); ++f) {
    const cv::Rect box = triangleBox(mesh, f, map);
    if (box.empty()) continue;
    const cv::Rect cells = grid.cellsNear(box, halo);
    for (int ty = cells.y; ty < cells.y + cells.height; ++ty)
      for (int tx = cells.x; tx < cells.x + cells.width; ++tx) bins[grid.index(tx, ty)].push_back(static_cast<std::uint32_t>(f));
  }
  return bins;
}

TangentSpaceBakeResult bakeTangentSpaceTile(const TangentMesh& mesh, const TangentFramesData& paper, const cv::Mat& detail,
                                            const TangentSpaceBakeOptions& o, cv::Rect tile, const std::vector<std::uint32_t>& triangles) {
  const cv::Size map = detail.size();
  const int halo = bakeTileHalo(o);
  const cv::Rect window = cv::Rect(tile.x - halo, tile.y - halo, tile.width + 2 * halo, tile.height + 2 * halo) & cv::Rect(0, 0, map.width, map.height);
  TangentSpaceBakeResult w;
  w.normals = cv::Mat(window.size(), CV_32FC3, cv::Scalar(0, 0, 1));
  w.coverage = cv::Mat::zeros(window.size(), CV_8UC1);
  const BakeContext ctx{mesh, paper, detail, w.normals, w.coverage, map, window};
  for (std::uint32_t f : triangles) rasterise(ctx, f);  // in index order, as the whole map's bands are
  dilateNormals(w.normals, w.coverage, o.padding);
  const cv::Rect inside = tile - window.tl();
  return {w.normals(inside).clone(), w.coverage(inside).clone()};
}

}  // namespace skg
