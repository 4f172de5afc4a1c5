#include "VirtualMold.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "common/SplitMix.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

// Deterministic integer hash -> [0, 1): the same seed gives the same mold on
// every machine.
double unit(std::uint64_t seed, std::int64_t a, std::int64_t b, std::uint64_t salt) {
  const std::uint64_t h = splitMix64(seed ^ splitMix64(static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull ^ splitMix64(static_cast<std::uint64_t>(b) + salt)));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Smooth value noise (bicubic-free: quintic fade) with its lattice corners
// remembered: neighbouring pixels share a lattice cell (18 pixels wide at
// the warp's first octave), so the corners' hashes are computed once per
// cell rather than once per pixel. The corner values, and so every result,
// are the ones computed afresh; only the repeated hashing goes.
class ValueNoise {
public:
  double operator()(std::uint64_t seed, double x, double y) {
    const double fx = std::floor(x), fy = std::floor(y);
    const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
    if (!known_ || ix != ix_ || iy != iy_ || seed != seed_) {
      a_ = unit(seed, ix, iy, 7), b_ = unit(seed, ix + 1, iy, 7), c_ = unit(seed, ix, iy + 1, 7), d_ = unit(seed, ix + 1, iy + 1, 7);
      ix_ = ix, iy_ = iy, seed_ = seed, known_ = true;
    }
    const double tx = x - fx, ty = y - fy;
    auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    const double u = fade(tx), v = fade(ty);
    return (a_ + (b_ - a_) * u) * (1 - v) + (c_ + (d_ - c_) * u) * v;
  }

private:
  bool known_ = false;
  std::int64_t ix_ = 0, iy_ = 0;
  std::uint64_t seed_ = 0;
  double a_ = 0, b_ = 0, c_ = 0, d_ = 0;
};

// The fractal sum of value noise; one remembered cell per octave.
class Fbm {
public:
  static constexpr int kMaxOctaves = 4;
  double operator()(std::uint64_t seed, double x, double y, int octaves) {
    double sum = 0, amp = 0.5, norm = 0;
    for (int o = 0; o < octaves && o < kMaxOctaves; ++o) {
      sum += amp * (noise_[static_cast<std::size_t>(o)](seed + o * 101, x, y) * 2 - 1);
      norm += amp;
      x *= 2.03;
      y *= 2.03;
      amp *= 0.5;
    }
    return sum / norm;
  }

private:
  std::array<ValueNoise, kMaxOctaves> noise_;
};

// Distance to the nearest cell border of a jittered-grid Worley pattern in
// the anisotropic metric (x / anisotropy): (F2 - F1) / 2. The nine feature
// points around the last cell are remembered, as ValueNoise remembers its
// corners.
class WorleyEdge {
public:
  double operator()(std::uint64_t seed, double x, double y, double cell, double anisotropy) {
    const double sx = x / (cell * anisotropy), sy = y / cell;
    const auto cx = static_cast<std::int64_t>(std::floor(sx)), cy = static_cast<std::int64_t>(std::floor(sy));
    if (!known_ || cx != cx_ || cy != cy_ || seed != seed_) {
      std::size_t k = 0;
      for (std::int64_t j = cy - 1; j <= cy + 1; ++j)
        for (std::int64_t i = cx - 1; i <= cx + 1; ++i, ++k) {
          px_[k] = i + 0.1 + 0.8 * unit(seed, i, j, 1);
          py_[k] = j + 0.1 + 0.8 * unit(seed, i, j, 2);
        }
      cx_ = cx, cy_ = cy, seed_ = seed, known_ = true;
    }
    double f1 = 1e9, f2 = 1e9;
    for (std::size_t k = 0; k < 9; ++k) {
      const double dx = (sx - px_[k]) * anisotropy, dy = sy - py_[k];
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d < f1) {
        f2 = f1;
        f1 = d;
      } else if (d < f2) {
        f2 = d;
      }
    }
    return 0.5 * (f2 - f1) * cell;
  }

private:
  bool known_ = false;
  std::int64_t cx_ = 0, cy_ = 0;
  std::uint64_t seed_ = 0;
  std::array<double, 9> px_{}, py_{};
};

}  // namespace

const std::vector<std::string>& skinRegionNames() {
  static const std::vector<std::string> names{"forehead", "nose", "cheek", "chin"};
  return names;
}

SkinRegion skinRegionFromName(const std::string& name) {
  if (name == "forehead") return SkinRegion::Forehead;
  if (name == "nose") return SkinRegion::Nose;
  if (name == "cheek") return SkinRegion::Cheek;
  if (name == "chin") return SkinRegion::Chin;
  throw std::invalid_argument("unknown skin region '" + name + "' (forehead, nose, cheek, chin)");
}

MoldRelief reliefFor(SkinRegion region) {
  switch (region) {
    // Long horizontal furrows (expression lines) over fine, elongated cells.
    case SkinRegion::Forehead: return {20, 1.6, 0.9, 1.1, 0.35, 1.6, 1.7, 1.6, 34, 1.8, 0.06};
    // Large, dense sebaceous pores, faint cells.
    case SkinRegion::Nose: return {22, 1.0, 0.5, 1.0, 0.2, 5.0, 2.6, 2.6, 0, 0, 0.05};
    // Fine polygonal cells with sparse pores.
    case SkinRegion::Cheek: return {14, 1.15, 1.0, 0.9, 0.4, 1.0, 1.5, 1.4, 0, 0, 0.05};
    // Medium cells, medium pores, slightly coarser grain.
    case SkinRegion::Chin: return {17, 1.05, 0.9, 1.0, 0.35, 2.2, 1.9, 1.8, 0, 0, 0.08};
  }
  throw std::logic_error("unknown region");
}

cv::Mat moldHeight(const MoldOptions& o) {
  if (o.size < 8) throw std::invalid_argument("a mold must be at least 8 pixels wide");
  const MoldRelief r = reliefFor(o.region);
  const double s = o.scale;
  const int n = o.size;
  cv::Mat h(n, n, CV_32FC1);
  skg::parallelFor(cv::Range(0, n), [&](const cv::Range& rows) {
    // One of each per call site: each remembers the cell its last pixel fell in.
    Fbm warpX, warpY, wrinklePhase, wrinkleStrength, grain;
    WorleyEdge cells, fineCells;
    for (int y = rows.start; y < rows.end; ++y) {
      float* row = h.ptr<float>(y);
      for (int x = 0; x < n; ++x) {
        // Domain warp: real furrows meander rather than run straight.
        const double wx = x + 2.5 * s * warpX(o.seed + 11, x / (18 * s), y / (18 * s), 3);
        const double wy = y + 2.5 * s * warpY(o.seed + 12, x / (18 * s), y / (18 * s), 3);
        double v = 0;
        const double e1 = cells(o.seed + 1, wx, wy, r.cellSize * s, r.cellAnisotropy);
        const double fw = r.furrowWidth * s;
        v -= r.furrowDepth * s * std::exp(-(e1 * e1) / (fw * fw));
        const double e2 = fineCells(o.seed + 2, wx, wy, 0.45 * r.cellSize * s, r.cellAnisotropy);
        const double sw = 0.6 * fw;
        v -= r.secondaryDepth * s * std::exp(-(e2 * e2) / (sw * sw));
        if (r.wrinkleDepth > 0) {
          const double spacing = r.wrinkleSpacing * s;
          const double phase = (wy + 4.0 * s * wrinklePhase(o.seed + 13, x / (60 * s), 0.5, 3)) / spacing;
          const double d = (phase - std::round(phase)) * spacing;
          const double ww = 1.6 * s;
          // Wrinkles fade in and out along their length.
          const double strength = 0.6 + 0.4 * wrinkleStrength(o.seed + 14, x / (40 * s), std::round(phase), 2);
          v -= r.wrinkleDepth * s * strength * std::exp(-(d * d) / (ww * ww));
        }
        v += r.grain * s * grain(o.seed + 15, x / (2.5 * s), y / (2.5 * s), 2);
        row[x] = static_cast<float>(v);
      }
    }
  });
  // Pores: a jittered grid thinned to the region's density; each a pit of
  // Gaussian profile whose depth follows its radius.
  const double cell = 8.0 * s;
  const double accept = std::min(1.0, r.poreDensity / 1000.0 * cell * cell);
  const int cells = static_cast<int>(std::ceil(n / cell)) + 1;
  for (int j = -1; j < cells; ++j)
    for (int i = -1; i < cells; ++i) {
      if (unit(o.seed + 3, i, j, 3) >= accept) continue;
      const double px = (i + unit(o.seed + 3, i, j, 4)) * cell, py = (j + unit(o.seed + 3, i, j, 5)) * cell;
      const double rad = r.poreRadius * s * (0.7 + 0.6 * unit(o.seed + 3, i, j, 6));
      const double depth = r.poreDepth * s * (rad / (r.poreRadius * s));
      const int x0 = std::max(0, static_cast<int>(px - 3 * rad)), x1 = std::min(n - 1, static_cast<int>(px + 3 * rad));
      const int y0 = std::max(0, static_cast<int>(py - 3 * rad)), y1 = std::min(n - 1, static_cast<int>(py + 3 * rad));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double dx = x - px, dy = y - py;
          h.at<float>(y, x) -= static_cast<float>(depth * std::exp(-(dx * dx + dy * dy) / (rad * rad)));
        }
    }
  // The curved mold: a spherical cap whose edge is tilted by curvatureDeg.
  if (o.curvatureDeg > 0) {
    const double half = 0.5 * n;
    const double R = half / std::sin(o.curvatureDeg * CV_PI / 180.0);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double dx = x + 0.5 - half, dy = y + 0.5 - half;
        h.at<float>(y, x) += static_cast<float>(std::sqrt(std::max(0.0, R * R - dx * dx - dy * dy)) - R);
      }
  }
  return h;
}

cv::Mat normalsFromHeight(const cv::Mat& height) {
  cv::Mat dx, dy;
  // Central differences; replicate at borders. Rows grow downward, y up: flip dy.
  cv::Sobel(height, dx, CV_32F, 1, 0, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::Sobel(height, dy, CV_32F, 0, 1, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::Mat n(height.size(), CV_32FC3);
  for (int y = 0; y < height.rows; ++y)
    for (int x = 0; x < height.cols; ++x) {
      const cv::Vec3f v(-dx.at<float>(y, x), dy.at<float>(y, x), 1.0f);
      n.at<cv::Vec3f>(y, x) = v / std::sqrt(v.dot(v));
    }
  return n;
}

std::vector<cv::Mat> photographMold(const cv::Mat& height, const cv::Mat& normals, const MoldLighting& l) {
  std::vector<cv::Mat> photos;
  const int w = height.cols, hgt = height.rows;
  for (std::size_t li = 0; li < l.directions.size(); ++li) {
    const glm::vec3 L = glm::normalize(l.directions[li]);
    const glm::vec3 H = glm::normalize(L + glm::vec3(0, 0, 1));
    cv::Mat img(height.size(), CV_32FC1);
    // Cast shadows: walk toward the light over the height field; the light
    // rises Lz / |Lxy| pixels of height per pixel travelled.
    const float lxy = std::sqrt(L.x * L.x + L.y * L.y);
    const float rise = lxy > 1e-6f ? L.z / lxy : 1e9f;
    double hmin, hmax;
    cv::minMaxLoc(height, &hmin, &hmax);
    const int maxSteps = lxy > 1e-6f ? static_cast<int>(std::ceil((hmax - hmin) / rise)) + 1 : 0;
    skg::parallelFor(cv::Range(0, hgt), [&](const cv::Range& rows) {
      for (int y = rows.start; y < rows.end; ++y)
        for (int x = 0; x < w; ++x) {
          const cv::Vec3f nv = normals.at<cv::Vec3f>(y, x);
          const float ndl = nv[0] * L.x + nv[1] * L.y + nv[2] * L.z;
          float v = static_cast<float>(l.albedo) * std::max(0.0f, ndl);
          if (l.specular > 0 && ndl > 0) {
            const float ndh = std::max(0.0f, nv[0] * H.x + nv[1] * H.y + nv[2] * H.z);
            v += static_cast<float>(l.specular * std::pow(ndh, l.shininess));
          }
          if (l.castShadows && v > 0 && maxSteps > 0) {
            const float h0 = height.at<float>(y, x);
            for (int t = 1; t <= maxSteps; ++t) {
              const int sx = static_cast<int>(std::lround(x + t * L.x / lxy));
              const int sy = static_cast<int>(std::lround(y - t * L.y / lxy));
              if (sx < 0 || sy < 0 || sx >= w || sy >= hgt) break;
              if (height.at<float>(sy, sx) > h0 + t * rise) {
                v = 0;
                break;
              }
            }
          }
          img.at<float>(y, x) = v;
        }
    });
    if (l.noise > 0) {
      cv::RNG rng(l.seed * 7919 + li);
      cv::Mat noise(img.size(), CV_32FC1);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, l.noise);
      img += noise;
    }
    img = cv::max(cv::min(img, 1.0), 0.0);
    if (l.bits == 8 || l.bits == 16) {
      const double q = l.bits == 8 ? 255.0 : 65535.0;
      img.convertTo(img, CV_32F, q);
      forEachPixel<float>(img, [](float& p) { p = std::round(p); });
      img.convertTo(img, CV_32F, 1.0 / q);
    }
    photos.push_back(img);
  }
  return photos;
}

}  // namespace skg
