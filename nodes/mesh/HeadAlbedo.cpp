// The default head's albedo (DefaultHead.h): painted from the surface, so
// that it is continuous across the UV seams. Each texel's surface point comes
// from the layout's rasterisation (UvRaster.h); its colour is a function of
// that point: angles about the cranium's centre place the features, and the
// mottling is 3D value noise of the position.
#include <algorithm>
#include <cmath>

#include "DefaultHead.h"
#include "UvRaster.h"
#include "common/Dilate.h"
#include "common/SplitMix.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// A feature's falloff: an elliptical Gaussian in (azimuth, elevation) degrees.
double bump(double phi, double eps, double p0, double e0, double sp, double se) {
  const double a = (phi - p0) / sp, b = (eps - e0) / se;
  return std::exp(-(a * a + b * b));
}

// Smooth value noise in 3D, cells of 1 unit, in [0, 1].
double valueNoise(std::uint64_t seed, const glm::dvec3& p) {
  const glm::dvec3 f = glm::floor(p), t = p - f, s = t * t * (3.0 - 2.0 * t);
  auto at = [&](double a, double b, double c) {
    const std::uint64_t h = splitMix64(seed ^ splitMix64(static_cast<std::uint64_t>(a + 1e6) * 73856093ull ^ static_cast<std::uint64_t>(b + 1e6) * 19349663ull ^
                                                         static_cast<std::uint64_t>(c + 1e6) * 83492791ull));
    return double(h >> 11) / 9007199254740992.0;
  };
  double v = 0;
  for (int k = 0; k < 8; ++k) {
    const int i = k & 1, j = (k >> 1) & 1, l = k >> 2;
    v += at(f.x + i, f.y + j, f.z + l) * (i ? s.x : 1 - s.x) * (j ? s.y : 1 - s.y) * (l ? s.z : 1 - s.z);
  }
  return v;
}

// Linear-light skin tones (a light-to-medium complexion).
const cv::Vec3d kBase(0.52, 0.31, 0.23), kRed(0.62, 0.26, 0.20), kLight(0.58, 0.37, 0.28), kLip(0.45, 0.16, 0.14), kBrow(0.10, 0.06, 0.04),
    kHair(0.06, 0.035, 0.025);

cv::Vec3d skinAt(const glm::dvec3& p, std::uint64_t seed) {
  // Angles on the cranium's ellipsoid (15 x 22.4 x 19.7 cm about the origin).
  const glm::dvec3 q = p / glm::dvec3(0.075, 0.112, 0.0985);
  const double phi = std::atan2(q.x, q.z) * 180.0 / 3.14159265358979, eps = std::atan2(q.y, std::hypot(q.x, q.z)) * 180.0 / 3.14159265358979;
  const double aphi = std::abs(phi);
  cv::Vec3d c = kBase;
  auto mix = [&c](const cv::Vec3d& t, double w) { c = c * (1 - w) + t * w; };
  mix(kLight, 0.6 * smoothstep(12, 35, eps) * smoothstep(60, 20, aphi));                          // forehead
  mix(kRed, 0.55 * (bump(phi, eps, -30, -8, 14, 10) + bump(phi, eps, 30, -8, 14, 10)));          // cheeks
  mix(kRed, 0.5 * bump(phi, eps, 0, -4, 5, 9));                                                   // nose
  mix(kLip, 0.85 * std::min(1.0, bump(phi, eps, 0, -22, 12, 2.4) + bump(phi, eps, 0, -27.5, 10, 2.4)));  // lips
  mix(kBrow, 0.8 * (bump(phi, eps, -18, 20, 10, 1.8) + bump(phi, eps, 18, 20, 10, 1.8)));           // eyebrows
  // The hairline, irregular at the scale of a few millimetres and receding at the temples.
  const double ragged = 6.0 * (valueNoise(seed + 2, p / 0.004) - 0.5) + 4.0 * (valueNoise(seed + 3, p / 0.012) - 0.5);
  mix(kHair, 0.95 * smoothstep(38, 52, eps + ragged + 10 * smoothstep(60, 110, aphi)));             // hairline
  mix(kHair, 0.9 * smoothstep(100, 120, aphi) * smoothstep(-45, -30, eps));                       // back of the head
  // Subtle mottling at two scales (6 mm and 1 mm cells).
  const double n = 0.06 * (valueNoise(seed, p / 0.006) - 0.5) + 0.03 * (valueNoise(seed + 1, p / 0.001) - 0.5);
  return c * (1.0 + n);
}

}  // namespace

cv::Mat makeHeadAlbedo(int width, int height, std::uint64_t seed) {
  const MeshData head = makeDefaultHead();
  const cv::Mat where = rasterizeSurfacePositions(head, cv::Size(width, height));
  cv::Mat img(height, width, CV_32FC4, cv::Scalar(kBase[0], kBase[1], kBase[2], 0.0));
  skg::parallelFor(cv::Range(0, height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y)
      for (int x = 0; x < width; ++x) {
        const cv::Vec4f w = where.at<cv::Vec4f>(y, x);
        if (w[3] == 0.0f) continue;
        const cv::Vec3d c = skinAt(glm::dvec3(w[0], w[1], w[2]), seed);
        img.at<cv::Vec4f>(y, x) = cv::Vec4f(float(c[0]), float(c[1]), float(c[2]), 1.0f);
      }
  });
  // The islands' borders extended outward a few rings (the mean of the
  // coloured 8-neighbours), so mip levels do not bleed the background in.
  // Grown texels keep alpha 0: they are not skin.
  cv::Mat alpha, covered;
  cv::extractChannel(img, alpha, 3);
  covered = alpha > 0;
  growCoverage<cv::Vec4f, cv::Vec3d>(
      img, covered, std::max(2, width / 256), 255, [](cv::Vec3d& sum, const cv::Vec4f& c) { sum += cv::Vec3d(c[0], c[1], c[2]); },
      [](cv::Vec3d sum, int n) {
        sum /= n;
        return cv::Vec4f(float(sum[0]), float(sum[1]), float(sum[2]), 0.0f);
      });
  return img;
}

}  // namespace skg
