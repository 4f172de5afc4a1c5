#include "Regions.h"

#include "common/NormalMaps.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "common/SplitMix.h"
#include "io/ImageFile.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

// Smooth value noise in [-1, 1] with quintic fade.
double valueNoise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto at = [&](std::int64_t a, std::int64_t b) {
    return double(splitMix64(seed ^ splitMix64(static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(b))) >> 11) /
               4503599627370496.0 -
           1.0;
  };
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double u = fade(x - fx), v = fade(y - fy);
  return (at(ix, iy) * (1 - u) + at(ix + 1, iy) * u) * (1 - v) + (at(ix, iy + 1) * (1 - u) + at(ix + 1, iy + 1) * u) * v;
}

}  // namespace

// Fractal noise (4 octaves, persistence 0.6): a curve that wanders at the
// wavelength and keeps wiggling at finer scales, like a hand-drawn seam.
double curveNoise(std::uint64_t seed, double x, double y) {
  double sum = 0, amp = 1, norm = 0, f = 1;
  for (int o = 0; o < 4; ++o) {
    sum += amp * valueNoise(seed + 31 * o, f * x, f * y);
    norm += amp;
    amp *= 0.6;
    f *= 2.03;
  }
  return sum / norm * 1.6;  // about unit amplitude
}

std::vector<NamedPoint> defaultRegionPoints() {
  // Where the default head's landmarks (HeadShape.h's headLandmark: each side
  // of the forehead, the nose, each cheek, each side of the chin) lie in its
  // UV layout, rounded to 1e-3; the test RegionMask.DefaultPointsAreTheDefaultHeadsLandmarks
  // recomputes them from the mesh (building the head here would cost every
  // process that lists the node types a second).
  auto at = [](const char* name, double u, double v) { return NamedPoint{name, {u, v}, 1.0}; };
  return {at("forehead", 0.174, 0.447), at("forehead", 0.239, 0.447), at("nose", 0.206, 0.314), at("cheek", 0.134, 0.290),
          at("cheek", 0.278, 0.290),    at("chin", 0.184, 0.133),     at("chin", 0.229, 0.133)};
}

std::vector<std::string> regionNamesOf(const std::vector<NamedPoint>& points) {
  std::vector<std::string> names;
  for (const auto& p : points)
    if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
  return names;
}

cv::Mat voronoiLabels(const std::vector<NamedPoint>& points, const std::vector<std::string>& names, cv::Size size, const cv::Mat& used) {
  if (points.empty()) throw std::invalid_argument("at least one region point is needed");
  std::vector<int> label(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    label[i] = static_cast<int>(std::find(names.begin(), names.end(), points[i].name) - names.begin());
  cv::Mat out(size, CV_32SC1);
  skg::parallelFor(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      int* row = out.ptr<int>(y);
      const unsigned char* u = used.empty() ? nullptr : used.ptr<unsigned char>(y);
      // Row 0 is the top of the image, v = 1.
      const double ty = (1.0 - (y + 0.5) / size.height) * size.height;
      for (int x = 0; x < size.width; ++x) {
        if (u && !u[x]) {
          row[x] = -1;
          continue;
        }
        double best = 1e300;
        int bestLabel = -1;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const double dx = x + 0.5 - points[i].position.x * size.width, dy = ty - points[i].position.y * size.height;
          const double d = std::sqrt(dx * dx + dy * dy) / points[i].weight;
          if (d < best) {
            best = d;
            bestLabel = label[i];
          }
        }
        row[x] = bestLabel;
      }
    }
  });
  return out;
}

cv::Mat curveLabels(const cv::Mat& labels, std::uint64_t seed, double amplitude, double wavelength) {
  cv::Mat out(labels.size(), CV_32SC1);
  const double f = 1.0 / std::max(1.0, wavelength);
  // A texel looks up the label at most `reach` texels away (|fractal| <= 1.6,
  // plus rounding), so one whose neighbourhood of that radius holds no other
  // region keeps its own label without evaluating the noise. Decided per
  // 32 x 32 tile from the range of labels in the tiles around it: the noise
  // (32 hashed lattice values a texel) is only evaluated near boundaries.
  constexpr int kTile = 32;
  const int reach = static_cast<int>(std::ceil(1.6 * std::abs(amplitude))) + 1;
  const int tilesX = (labels.cols + kTile - 1) / kTile, tilesY = (labels.rows + kTile - 1) / kTile;
  std::vector<int> lo(std::size_t(tilesX) * tilesY, INT_MAX), hi(lo.size(), -1);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (l[x] >= 0) {
        const std::size_t t = std::size_t(y / kTile) * tilesX + x / kTile;
        lo[t] = std::min(lo[t], l[x]);
        hi[t] = std::max(hi[t], l[x]);
      }
  }
  const int around = (reach + kTile - 1) / kTile;
  std::vector<unsigned char> mixed(lo.size(), 0);
  for (int ty = 0; ty < tilesY; ++ty)
    for (int tx = 0; tx < tilesX; ++tx) {
      int a = INT_MAX, b = -1;
      for (int ny = std::max(0, ty - around); ny <= std::min(tilesY - 1, ty + around); ++ny)
        for (int nx = std::max(0, tx - around); nx <= std::min(tilesX - 1, tx + around); ++nx) {
          a = std::min(a, lo[std::size_t(ny) * tilesX + nx]);
          b = std::max(b, hi[std::size_t(ny) * tilesX + nx]);
        }
      mixed[std::size_t(ty) * tilesX + tx] = b >= 0 && a != b;
    }
  skg::parallelFor(cv::Range(0, labels.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const int* own = labels.ptr<int>(y);
      int* o = out.ptr<int>(y);
      const unsigned char* tileMixed = &mixed[std::size_t(y / kTile) * tilesX];
      for (int x = 0; x < labels.cols; ++x) {
        if (own[x] < 0 || !tileMixed[x / kTile]) {
          o[x] = own[x];
          continue;
        }
        const int sx = std::clamp(static_cast<int>(std::lround(x + amplitude * curveNoise(seed, x * f, y * f))), 0, labels.cols - 1);
        const int sy = std::clamp(static_cast<int>(std::lround(y + amplitude * curveNoise(seed + 17, x * f, y * f))), 0, labels.rows - 1);
        const int l = labels.at<int>(sy, sx);
        o[x] = l >= 0 ? l : own[x];
      }
    }
  });
  return out;
}

cv::Mat regionMask(const cv::Mat& labels, int label, int margin) {
  cv::Mat m = labels == label;
  if (margin <= 0) return m;
  // Grown by a Euclidean distance transform: O(1) per texel whatever the
  // margin (a dilation with a disc of that size is O(margin) per texel).
  cv::Mat outside = m == 0, dist;
  cv::distanceTransform(outside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return dist <= static_cast<float>(margin);
}

double boundaryLength(const cv::Mat& labels) {
  double len = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int a = labels.at<int>(y, x);
      if (a < 0) continue;
      if (x + 1 < labels.cols) {
        const int b = labels.at<int>(y, x + 1);
        if (b >= 0 && b != a) ++len;
      }
      if (y + 1 < labels.rows) {
        const int b = labels.at<int>(y + 1, x);
        if (b >= 0 && b != a) ++len;
      }
    }
  return len;
}

std::vector<cv::Vec3b> regionIdPalette(std::size_t regions) {
  static const cv::Vec3b kFirst[] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}, {255, 0, 255}, {0, 255, 255},
                                     {255, 128, 0}, {128, 0, 255}, {0, 255, 128}, {255, 0, 128}, {128, 255, 0}, {0, 128, 255}};
  std::vector<cv::Vec3b> palette;
  for (std::size_t i = 0; i < regions; ++i) {
    if (i < std::size(kFirst)) {
      palette.push_back(kFirst[i]);
      continue;
    }
    // Golden-angle hues at alternating value, skipping any colour already used.
    for (std::size_t k = i;; ++k) {
      const double hue = std::fmod(k * 137.50776405, 360.0), value = (k % 2) ? 0.75 : 1.0, sat = (k % 3) ? 1.0 : 0.6;
      const double c = value * sat, x = c * (1 - std::abs(std::fmod(hue / 60.0, 2.0) - 1)), m = value - c;
      double r = 0, g = 0, b = 0;
      const int sector = static_cast<int>(hue / 60.0);
      if (sector == 0) r = c, g = x;
      else if (sector == 1) r = x, g = c;
      else if (sector == 2) g = c, b = x;
      else if (sector == 3) g = x, b = c;
      else if (sector == 4) r = x, b = c;
      else r = c, b = x;
      const cv::Vec3b colour(cv::saturate_cast<uchar>((r + m) * 255), cv::saturate_cast<uchar>((g + m) * 255), cv::saturate_cast<uchar>((b + m) * 255));
      if (colour != cv::Vec3b(0, 0, 0) && std::find(palette.begin(), palette.end(), colour) == palette.end()) {
        palette.push_back(colour);
        break;
      }
    }
  }
  return palette;
}

cv::Mat regionIdImage(const cv::Mat& labels, std::size_t regions) {
  const std::vector<cv::Vec3b> palette = regionIdPalette(regions);
  // The palette's codes / 255, sRGB-decoded as every writer encodes them (io/ImageFile.h).
  cv::Mat codes(1, static_cast<int>(palette.size()), CV_32FC3);
  for (std::size_t i = 0; i < palette.size(); ++i) codes.at<cv::Vec3f>(0, static_cast<int>(i)) = cv::Vec3f(palette[i]) / 255.0f;
  if (!palette.empty()) srgbToLinearInPlace(codes);
  std::vector<cv::Vec3f> linear(codes.begin<cv::Vec3f>(), codes.end<cv::Vec3f>());
  cv::Mat out(labels.size(), CV_32FC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (l[x] >= 0 && static_cast<std::size_t>(l[x]) < linear.size()) o[x] = linear[l[x]];
  }
  return out;
}

}  // namespace skg
