#include "DefaultHead.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/SplitMix.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double gauss(double d2) { return std::exp(-d2); }

// A feature's falloff: elliptical Gaussian in (phi, eps) degrees.
double bump(double phi, double eps, double p0, double e0, double sp, double se) {
  const double a = (phi - p0) / sp, b = (eps - e0) / se;
  return gauss(a * a + b * b);
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Offset along the surface, in metres, of every facial feature at (phi, eps).
double featureOffset(double phi, double eps) {
  if (phi > 180) phi -= 360;  // the back island runs past 180 degrees
  const double aphi = std::abs(phi);
  double h = 0;
  h += 0.006 * bump(phi, eps, 0, 21, 30, 4.5);                                  // brow ridge
  h -= 0.013 * (bump(phi, eps, -18, 9, 9, 6.5) + bump(phi, eps, 18, 9, 9, 6.5));  // eye sockets
  // Nose: a ridge growing from the brow to the tip, then the base tucking in.
  const double ridge = smoothstep(16, -7, eps) * (eps > -7 ? 1.0 : std::max(0.0, 1.0 - (-7 - eps) / 7.0));
  h += 0.026 * ridge * gauss(std::pow(phi / (3.2 + 2.0 * smoothstep(10, -8, eps)), 2));
  h += 0.007 * (bump(phi, eps, -6, -10, 3.5, 3) + bump(phi, eps, 6, -10, 3.5, 3));  // nose wings
  h += 0.006 * (bump(phi, eps, -37, -3, 13, 8) + bump(phi, eps, 37, -3, 13, 8));    // cheekbones
  h += 0.006 * bump(phi, eps, 0, -20.5, 12, 2.4);                                // upper lip
  h += 0.0065 * bump(phi, eps, 0, -26, 10.5, 2.6);                               // lower lip
  h -= 0.003 * bump(phi, eps, 0, -23.2, 11, 0.9);                                // mouth line
  h += 0.012 * bump(phi, eps, 0, -39, 12, 6);                                    // chin
  h += 0.006 * (bump(phi, eps, -42, -36, 14, 7) + bump(phi, eps, 42, -36, 14, 7));   // jaw angles
  h -= 0.004 * (bump(phi, eps, -25, -28, 8, 8) + bump(phi, eps, 25, -28, 8, 8));   // beside the mouth
  h += 0.016 * (bump(aphi, eps, 92, 2, 5, 11));                                  // ears
  return h;
}

// The UV layout (DefaultHead.h): face island u = 0.5 +- kFaceHalfWidth,
// face elevations in v [kFaceV0, kFaceV1], back island u [kBackU0, kBackU1].
constexpr double kFaceHalfWidth = 0.35, kFaceV0 = 0.03, kFaceV1 = 0.97, kBackU0 = 0.87, kBackU1 = 0.99;

// The inverse of the layout's v(eps): face elevations get most of the height.
double elevationOfV(double v) {
  if (v < kFaceV0) return -90 + 35.0 * v / kFaceV0;
  if (v <= kFaceV1) return -55 + 115.0 * (v - kFaceV0) / (kFaceV1 - kFaceV0);
  return 60 + 30.0 * (v - kFaceV1) / (1 - kFaceV1);
}
double widthFactor(double eps) { return 0.5 + 0.5 * std::cos(std::clamp(eps, -70.0, 70.0) * kDeg); }

glm::dvec3 headPoint(double phi, double eps) {
  const double cp = std::cos(phi * kDeg), sp = std::sin(phi * kDeg), ce = std::cos(eps * kDeg), se = std::sin(eps * kDeg);
  // Cranium: an ellipsoid, fuller at the back, narrowing into the jaw below the cheekbones.
  // Every term is continuous in phi: a step here shows as a crease.
  double ax = 0.075, ay = 0.112, az = 0.0985 - 0.0035 * cp;
  const double jaw = smoothstep(0, -45, eps);
  ax *= 1.0 - 0.2 * smoothstep(-5, -45, eps) * (0.6 + 0.4 * cp * cp);
  az *= 1.0 - 0.08 * jaw * (0.75 + 0.25 * cp);
  glm::dvec3 p(ax * ce * sp, ay * se, az * ce * cp);
  // Neck: below the jaw the surface becomes a tube of ~5.5 cm radius going down.
  const double neck = smoothstep(-48, -80, eps);
  if (neck > 0) {
    const glm::dvec3 tube(0.047 * sp, -0.095 - 0.05 * (-48 - eps) / 42.0, 0.05 * cp - 0.018);
    p = p * (1 - neck) + tube * neck;
  }
  // Features along the ellipsoid's normal (its gradient direction).
  const glm::dvec3 grad = glm::normalize(glm::dvec3(p.x / (ax * ax), p.y / (ay * ay), p.z / (az * az)));
  return p + grad * featureOffset(phi, eps) * (1.0 - neck);
}

glm::dvec3 headNormal(double phi, double eps) {
  const double h = 0.05;
  const glm::dvec3 dphi = headPoint(phi + h, eps) - headPoint(phi - h, eps);
  const glm::dvec3 deps = headPoint(phi, std::min(eps + h, 89.99)) - headPoint(phi, std::max(eps - h, -89.99));
  glm::dvec3 n = glm::cross(dphi, deps);
  // Outward: away from the head's axis at the point's height below the
  // cranium's centre (the neck's normals are horizontal), from the centre above.
  const glm::dvec3 p = headPoint(phi, eps);
  const glm::dvec3 axis(0, std::min(p.y, -0.02), p.y < -0.02 ? -0.018 : 0.0);
  if (glm::length(n) < 1e-12) n = p - axis;
  if (glm::dot(n, p - axis) < 0) n = -n;
  return glm::normalize(n);
}

}  // namespace

MeshData makeDefaultHead(const HeadOptions& o) {
  MeshData m;
  auto island = [&](int cols, double phi0, double phi1, auto uOf) {
    const unsigned base = static_cast<unsigned>(m.positions.size());
    for (int j = 0; j <= o.rows; ++j) {
      // Rows uniform in v: face elevations get most of them.
      const double v = double(j) / o.rows;
      const double eps = std::clamp(elevationOfV(v), -89.5, 89.5);
      for (int i = 0; i <= cols; ++i) {
        const double phi = phi0 + (phi1 - phi0) * i / cols;
        m.positions.push_back(glm::vec3(headPoint(phi, eps) * double(o.scale)));
        m.normals.push_back(glm::vec3(headNormal(phi, eps)));
        m.uvs.emplace_back(static_cast<float>(uOf(phi, eps)), static_cast<float>(v));
      }
    }
    for (int j = 0; j < o.rows; ++j)
      for (int i = 0; i < cols; ++i) {
        const unsigned a = base + j * (cols + 1) + i, b = a + cols + 1;
        // Counter-clockwise seen from outside.
        m.triangles.emplace_back(a, a + 1, b + 1);
        m.triangles.emplace_back(a, b + 1, b);
      }
  };
  island(o.faceColumns, -75.0, 75.0, [](double phi, double eps) { return 0.5 + kFaceHalfWidth * (phi / 75.0) * widthFactor(eps); });
  island(o.backColumns, 75.0, 285.0, [](double phi, double) { return kBackU0 + (kBackU1 - kBackU0) * (phi - 75.0) / 210.0; });
  // Make every triangle face outward (the grids' orientation depends on the
  // direction of phi): flip any whose normal disagrees with its vertices'.
  for (glm::uvec3& t : m.triangles) {
    const glm::vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    if (glm::dot(n, m.normals[t.x] + m.normals[t.y] + m.normals[t.z]) < 0) std::swap(t.y, t.z);
  }
  return m;
}

bool headDirectionAt(double u, double v, double& phi, double& eps) {
  eps = elevationOfV(std::clamp(v, 0.0, 1.0));
  if (u >= kBackU0 && u <= kBackU1) {
    phi = 75.0 + 210.0 * (u - kBackU0) / (kBackU1 - kBackU0);
    return true;
  }
  phi = (u - 0.5) / (kFaceHalfWidth * widthFactor(eps)) * 75.0;
  const bool inside = std::abs(phi) <= 75.0;
  phi = std::clamp(phi, -75.0, 75.0);
  return inside;
}

cv::Mat makeHeadAlbedo(int width, int height, std::uint64_t seed) {
  cv::Mat img(height, width, CV_32FC4);
  // Linear-light skin tones (a light-to-medium complexion).
  const cv::Vec3d base(0.52, 0.31, 0.23), red(0.62, 0.26, 0.20), light(0.58, 0.37, 0.28), lip(0.45, 0.16, 0.14),
      brow(0.10, 0.06, 0.04), hair(0.06, 0.035, 0.025);
  auto noise = [seed](double x, double y) {
    // Smooth value noise at the given scale (cells of 1 unit).
    const double fx = std::floor(x), fy = std::floor(y), tx = x - fx, ty = y - fy;
    auto at = [&](double a, double b) {
      return double(splitMix64(seed ^ splitMix64(static_cast<std::uint64_t>(a + 1e6) * 73856093ull ^ static_cast<std::uint64_t>(b + 1e6) * 19349663ull)) >> 11) /
             9007199254740992.0;
    };
    const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
    return (at(fx, fy) * (1 - sx) + at(fx + 1, fy) * sx) * (1 - sy) + (at(fx, fy + 1) * (1 - sx) + at(fx + 1, fy + 1) * sx) * sy;
  };
  skg::parallelFor(cv::Range(0, height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y)
      for (int x = 0; x < width; ++x) {
        // Row 0 is the top of the image: v = 1 - (y + 0.5) / height.
        const double u = (x + 0.5) / width, v = 1.0 - (y + 0.5) / height;
        double phi, eps;
        const bool inside = headDirectionAt(u, v, phi, eps);
        const double aphi = std::abs(phi > 180 ? phi - 360 : phi);
        cv::Vec3d c = base;
        auto mix = [&c](const cv::Vec3d& t, double w) { c = c * (1 - w) + t * w; };
        mix(light, 0.6 * smoothstep(12, 35, eps) * smoothstep(60, 20, aphi));                    // forehead
        mix(red, 0.55 * (bump(phi, eps, -30, -8, 14, 10) + bump(phi, eps, 30, -8, 14, 10)));      // cheeks
        mix(red, 0.5 * bump(phi, eps, 0, -4, 5, 9));                                             // nose
        mix(lip, 0.85 * std::min(1.0, bump(phi, eps, 0, -20.5, 11, 2.2) + bump(phi, eps, 0, -26, 10, 2.4)));  // lips
        mix(brow, 0.8 * (bump(phi, eps, -18, 18.5, 10, 1.6) + bump(phi, eps, 18, 18.5, 10, 1.6)));  // eyebrows
        mix(hair, 0.95 * smoothstep(45, 62, eps + 10 * smoothstep(60, 110, aphi)));              // hairline
        mix(hair, 0.9 * smoothstep(100, 120, aphi) * smoothstep(-45, -30, eps));                 // back of the head
        // Subtle mottling at two scales.
        const double n = 0.06 * (noise(u * 60, v * 30) - 0.5) + 0.03 * (noise(u * 400, v * 200) - 0.5);
        c *= 1.0 + n;
        img.at<cv::Vec4f>(y, x) = cv::Vec4f(float(c[0]), float(c[1]), float(c[2]), inside ? 1.0f : 0.0f);
      }
  });
  return img;
}

}  // namespace skg
