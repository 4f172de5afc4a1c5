#include "EnvironmentLighting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "LobeTable.h"
#include "NormalVariance.h"
#include "PrefilteredLobes.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr float kPi = 3.14159265358979f;

// The real spherical harmonics up to l = 2, in irradianceSH's order.
std::array<float, 9> shBasis(const glm::vec3& d) {
  return {0.282095f,
          0.488603f * d.y,
          0.488603f * d.z,
          0.488603f * d.x,
          1.092548f * d.x * d.y,
          1.092548f * d.y * d.z,
          0.315392f * (3.0f * d.z * d.z - 1.0f),
          1.092548f * d.x * d.z,
          0.546274f * (d.x * d.x - d.y * d.y)};
}

// Bilinear read of an equirectangular map, wrapping around in azimuth.
glm::vec3 sampleEquirect(const cv::Mat& map, const glm::vec3& d) {
  const glm::vec2 uv = equirectCoordinate(d);
  const float x = uv.x * float(map.cols) - 0.5f, y = std::clamp(uv.y * float(map.rows) - 0.5f, 0.0f, float(map.rows - 1));
  const int x0 = int(std::floor(x)), y0 = std::min(int(y), map.rows - 1), y1 = std::min(y0 + 1, map.rows - 1);
  const float fx = x - float(x0), fy = y - float(y0);
  auto at = [&](int r, int c) {
    const cv::Vec3f& p = map.at<cv::Vec3f>(r, ((c % map.cols) + map.cols) % map.cols);
    return glm::vec3(p[0], p[1], p[2]);
  };
  return glm::mix(glm::mix(at(y0, x0), at(y0, x0 + 1), fx), glm::mix(at(y1, x0), at(y1, x0 + 1), fx), fy);
}

// Solid angle of texel (i, j) of an n x n cube face.
float texelSolidAngle(int i, int j, int n) {
  const float s = 2.0f * (float(i) + 0.5f) / float(n) - 1.0f, t = 2.0f * (float(j) + 0.5f) / float(n) - 1.0f;
  const float texel = 2.0f / float(n);
  return texel * texel / std::pow(1.0f + s * s + t * t, 1.5f);
}

std::array<cv::Mat, 6> boxDownsample(const std::array<cv::Mat, 6>& faces) {
  std::array<cv::Mat, 6> out;
  for (int f = 0; f < 6; ++f) cv::resize(faces[f], out[f], cv::Size(faces[f].cols / 2, faces[f].rows / 2), 0, 0, cv::INTER_AREA);
  return out;
}

// Level `faces`'s radiance convolved with the normalised lobe max(d.u, 0)^n, read from `source`.
void prefilterLevel(const std::array<cv::Mat, 6>& source, float exponent, std::array<cv::Mat, 6>& faces) {
  const int sn = source[0].rows, n = faces[0].rows;
  std::vector<glm::vec3> dirs, radiance;
  std::vector<float> solid;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < sn; ++j)
      for (int i = 0; i < sn; ++i) {
        dirs.push_back(glm::normalize(cubeDirection(f, (float(i) + 0.5f) / float(sn), (float(j) + 0.5f) / float(sn))));
        const cv::Vec3f& p = source[f].at<cv::Vec3f>(j, i);
        radiance.emplace_back(p[0], p[1], p[2]);
        solid.push_back(texelSolidAngle(i, j, sn));
      }
  // Lobe values below 1e-4 of the peak are left out.
  const float cutoff = std::exp(std::log(1e-4f) / exponent);
  parallelFor(cv::Range(0, 6 * n), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      const int f = r / n, j = r % n;
      cv::Vec3f* out = faces[f].ptr<cv::Vec3f>(j);
      for (int i = 0; i < n; ++i) {
        const glm::vec3 d = glm::normalize(cubeDirection(f, (float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n)));
        glm::vec3 sum(0.0f);
        float weight = 0.0f;
        for (std::size_t k = 0; k < dirs.size(); ++k) {
          const float c = glm::dot(d, dirs[k]);
          if (c <= cutoff) continue;
          const float w = std::exp(exponent * std::log(c)) * solid[k];
          sum += w * radiance[k];
          weight += w;
        }
        const glm::vec3 v = weight > 0.0f ? sum / weight : glm::vec3(0.0f);
        out[i] = cv::Vec3f(v.x, v.y, v.z);
      }
    }
  });
}

}  // namespace

glm::vec3 equirectDirection(float u, float v) {
  const float phi = (u - 0.5f) * 2.0f * kPi, el = (0.5f - v) * kPi;
  return {std::cos(el) * std::sin(phi), std::sin(el), -std::cos(el) * std::cos(phi)};
}

glm::vec2 equirectCoordinate(const glm::vec3& d) {
  const glm::vec3 n = glm::normalize(d);
  const float phi = std::atan2(n.x, -n.z), el = std::asin(std::clamp(n.y, -1.0f, 1.0f));
  return {phi / (2.0f * kPi) + 0.5f, 0.5f - el / kPi};
}

glm::vec3 cubeDirection(int face, float s, float t) {
  const float sc = 2.0f * s - 1.0f, tc = 2.0f * t - 1.0f;
  switch (face) {
    case 0: return {1.0f, -tc, -sc};
    case 1: return {-1.0f, -tc, sc};
    case 2: return {sc, 1.0f, tc};
    case 3: return {sc, -1.0f, -tc};
    case 4: return {sc, -tc, 1.0f};
    default: return {-sc, -tc, -1.0f};
  }
}

namespace {

void validateEquirect(const cv::Mat& equirect) {
  if (equirect.type() != CV_32FC3)
    throw std::invalid_argument("the environment must be linear RGB float (it has " + std::to_string(equirect.channels()) +
                                " channels of depth " + std::to_string(equirect.depth()) + ")");
  if (equirect.cols < 8 || equirect.rows < 4 || equirect.cols > 16384 || equirect.rows > 16384)
    throw std::invalid_argument("the environment is " + std::to_string(equirect.cols) + "x" + std::to_string(equirect.rows) +
                                ": an equirectangular map from 8x4 to 16384x16384 is needed");
  if (!cv::checkRange(equirect, true, nullptr, 0.0, 1e30))
    throw std::invalid_argument("the environment has negative, NaN or infinite radiance");
}

// Averaged down to `width` columns when wider: texels then read an area, not a point.
cv::Mat reducedTo(const cv::Mat& equirect, int width) {
  if (equirect.cols <= width) return equirect;
  cv::Mat map;
  cv::resize(equirect, map, cv::Size(width, std::max(2, equirect.rows * width / equirect.cols)), 0, 0, cv::INTER_AREA);
  return map;
}

std::array<glm::vec3, 9> irradianceOfValidated(const cv::Mat& map) {
  // Project the radiance on the nine harmonics, then convolve with the clamped cosine.
  const float dPhi = 2.0f * kPi / float(map.cols), dEl = kPi / float(map.rows);
  std::array<glm::dvec3, 9> lm{};
  for (int y = 0; y < map.rows; ++y) {
    const float v = (float(y) + 0.5f) / float(map.rows), solid = dPhi * dEl * std::cos((0.5f - v) * kPi);
    for (int x = 0; x < map.cols; ++x) {
      const glm::vec3 d = equirectDirection((float(x) + 0.5f) / float(map.cols), v);
      const cv::Vec3f& p = map.at<cv::Vec3f>(y, x);
      const std::array<float, 9> basis = shBasis(d);
      for (int i = 0; i < 9; ++i) lm[i] += glm::dvec3(p[0], p[1], p[2]) * double(basis[i] * solid);
    }
  }
  const float band[9] = {kPi, 2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4, kPi / 4, kPi / 4, kPi / 4, kPi / 4};
  std::array<glm::vec3, 9> sh;
  for (int i = 0; i < 9; ++i) sh[i] = glm::vec3(lm[i]) * band[i];
  return sh;
}

}  // namespace

std::array<glm::vec3, 9> irradianceSHOf(const cv::Mat& equirect) {
  validateEquirect(equirect);
  return irradianceOfValidated(reducedTo(equirect, 256));
}

PrefilteredEnvironment prefilterEnvironment(const cv::Mat& equirect, int faceSize) {
  validateEquirect(equirect);
  if (faceSize < 8 || faceSize > 512 || (faceSize & (faceSize - 1)))
    throw std::invalid_argument("the environment's cube faces must be a power of two from 8 to 512");
  const cv::Mat map = reducedTo(equirect, 4 * faceSize);
  PrefilteredEnvironment env;
  env.irradianceSH = irradianceOfValidated(map);

  // Level 0: the radiance itself; each further level one Phong lobe wider, from the plain radiance
  // at twice its size (at least 8), so that levels do not blur each other's blur.
  std::array<cv::Mat, 6> base;
  for (int f = 0; f < 6; ++f) {
    base[f].create(faceSize, faceSize, CV_32FC3);
    for (int j = 0; j < faceSize; ++j)
      for (int i = 0; i < faceSize; ++i) {
        const glm::vec3 c = sampleEquirect(map, cubeDirection(f, (float(i) + 0.5f) / float(faceSize), (float(j) + 0.5f) / float(faceSize)));
        base[f].at<cv::Vec3f>(j, i) = cv::Vec3f(c.x, c.y, c.z);
      }
  }
  std::vector<std::array<cv::Mat, 6>> plain{base};
  while (plain.back()[0].rows > 8) plain.push_back(boxDownsample(plain.back()));
  env.levels.push_back(base);
  for (int size = faceSize / 2, level = 1; size >= 1; size /= 2, ++level) {
    std::array<cv::Mat, 6> faces;
    for (auto& f : faces) f.create(size, size, CV_32FC3);
    const std::size_t source = std::min<std::size_t>(std::size_t(level - 1), plain.size() - 1);
    prefilterLevel(plain[source], kLevelExponent0 / std::pow(4.0f, float(level)), faces);
    env.levels.push_back(std::move(faces));
  }
  return env;
}

glm::vec3 irradianceAt(const std::array<glm::vec3, 9>& sh, const glm::vec3& n) {
  const std::array<float, 9> basis = shBasis(n);
  glm::vec3 e(0.0f);
  for (int i = 0; i < 9; ++i) e += sh[i] * basis[i];
  return glm::max(e, glm::vec3(0.0f));
}

float levelForExponent(float exponent, int levelCount) {
  return std::clamp(0.5f * std::log2(kLevelExponent0 / std::max(exponent, 1e-3f)), 0.0f, float(levelCount - 1));
}

glm::vec3 samplePrefiltered(const PrefilteredEnvironment& env, const glm::vec3& d, float level) {
  auto read = [&](int l) {
    const glm::vec3 a = glm::abs(d);
    int face;
    float ma;
    if (a.x >= a.y && a.x >= a.z) face = d.x > 0 ? 0 : 1, ma = a.x;
    else if (a.y >= a.z) face = d.y > 0 ? 2 : 3, ma = a.y;
    else face = d.z > 0 ? 4 : 5, ma = a.z;
    const glm::vec3 q = d / ma;
    // Invert cubeDirection's table for this face.
    float sc, tc;
    switch (face) {
      case 0: sc = -q.z, tc = -q.y; break;
      case 1: sc = q.z, tc = -q.y; break;
      case 2: sc = q.x, tc = q.z; break;
      case 3: sc = q.x, tc = -q.z; break;
      case 4: sc = q.x, tc = -q.y; break;
      default: sc = -q.x, tc = -q.y; break;
    }
    const cv::Mat& m = env.levels[std::size_t(l)][std::size_t(face)];
    const int n = m.rows;
    const float x = std::clamp((sc + 1.0f) * 0.5f * float(n) - 0.5f, 0.0f, float(n - 1));
    const float y = std::clamp((tc + 1.0f) * 0.5f * float(n) - 0.5f, 0.0f, float(n - 1));
    const int x0 = std::min(int(x), std::max(0, n - 2)), y0 = std::min(int(y), std::max(0, n - 2));
    const int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
    const float fx = x - float(x0), fy = y - float(y0);
    auto at = [&](int r, int c) {
      const cv::Vec3f& p = m.at<cv::Vec3f>(r, c);
      return glm::vec3(p[0], p[1], p[2]);
    };
    return glm::mix(glm::mix(at(y0, x0), at(y0, x1), fx), glm::mix(at(y1, x0), at(y1, x1), fx), fy);
  };
  const int last = int(env.levels.size()) - 1;
  level = std::clamp(level, 0.0f, float(last));
  const int l0 = std::min(int(level), last), l1 = std::min(l0 + 1, last);
  return glm::mix(read(l0), read(l1), level - float(l0));
}

namespace {

float* tableRow(LobeAlbedoTable& t, int row, int k) { return &t.rgba[std::size_t((row * t.size + k) * 4)]; }

// Every layer's directions, and layers 1.. of the albedo, from the albedo's
// layer 0. The viewer is at angle t from n: v = (sin t, 0, cos t) with n = z.
// A normal n' at polar angle a from n (density exp(k (cos a - 1)) sin a) and
// azimuth p sees n'.v = cos a cos t + sin a sin t cos p; the sums run over
// p in [0, pi] (the other half mirrors it: the directions' y cancels).
// Normals facing away read the albedo at n.v = 0, as the shader's clamp does.
void spreadLobeAlbedo(LobeAlbedoTable& t, const LafortuneBrdf& brdf) {
  constexpr int kPolar = 24, kAzimuth = 12;
  const int size = t.size, layers = t.layers;
  // Layer 0 on its own, read while the other layers are written: at() on the
  // layered table would touch layer 1 too (at a weight of 0).
  LobeAlbedoTable base;
  base.size = size;
  for (int lobe = 0; lobe < 3; ++lobe) base.rgba.insert(base.rgba.end(), tableRow(t, lobe * layers, 0), tableRow(t, lobe * layers, 0) + 4 * size);
  parallelFor(cv::Range(0, layers), [&](const cv::Range& range) {
    for (int l = range.start; l < range.end; ++l) {
      const double variance = l > 0 ? decodeNormalVariance(float(l) / float(layers - 1)) : 0.0;
      // The spread's normals and weights, the same for every view angle.
      std::vector<glm::vec3> normals;
      std::vector<double> weights;
      double total = 0.0;
      if (l > 0) {
        const double kappa = spreadConcentration(variance);
        // Past 6 / sqrt(kappa) the density is below e^-18 of its peak.
        const double maxPolar = std::min(double(kPi), 6.0 / std::sqrt(kappa));
        for (int a = 0; a < kPolar; ++a) {
          const double polar = (a + 0.5) / kPolar * maxPolar;
          const double w = std::exp(kappa * (std::cos(polar) - 1.0)) * std::sin(polar);
          for (int p = 0; p < kAzimuth; ++p) {
            const double azimuth = (p + 0.5) / kAzimuth * kPi;
            normals.emplace_back(float(std::sin(polar) * std::cos(azimuth)), float(std::sin(polar) * std::sin(azimuth)), float(std::cos(polar)));
            weights.push_back(w);
            total += w;
          }
        }
      }
      for (int k = 0; k < size; ++k) {
        const float cosView = float(k) / float(size - 1), sinView = std::sqrt(std::max(0.0f, 1.0f - cosView * cosView));
        const glm::vec3 v(sinView, 0.0f, cosView);
        for (int lobe = 0; lobe < 3; ++lobe) {
          const LafortuneLobe& lb = brdf.lobes[std::size_t(lobe)];
          const float exponent = (lb.n.x + lb.n.y + lb.n.z) / 3.0f;
          float* dir = tableRow(t, (3 + lobe) * layers + l, k);
          const glm::vec3 atNormal = lobeLookupDirection(lb, v, glm::vec3(0, 0, 1));
          if (l == 0 || isMirrorLobe(lb)) {
            // A mirror lobe keeps its albedo and direction, and widens by its
            // exponent as the lights' lobes do (LobeTable.h's spread).
            dir[0] = atNormal.x, dir[1] = atNormal.z;
            dir[2] = float(0.5 * std::log2(1.0 + double(lobeSpread(lb.cxy.y, lb.cz.y)) * exponent * variance));
            if (l > 0) std::copy_n(&base.rgba[std::size_t((lobe * size + k) * 4)], 4, tableRow(t, lobe * layers + l, k));
            continue;
          }
          glm::dvec3 albedo(0.0), direction(0.0);
          double weight = 0.0;
          for (std::size_t j = 0; j < normals.size(); ++j) {
            const glm::vec3 A = base.at(lobe, std::max(glm::dot(normals[j], v), 0.0f));
            const glm::vec3 d = lobeLookupDirection(lb, v, normals[j]);
            const double w = weights[j];
            albedo += w * glm::dvec3(A);
            weight += w * A.y;
            direction += w * double(A.y) * glm::dvec3(d.x, 0.0, d.z);
          }
          const glm::dvec3 mean = albedo / total;
          float* out = tableRow(t, lobe * layers + l, k);
          out[0] = float(mean.x), out[1] = float(mean.y), out[2] = float(mean.z);
          const glm::dvec3 m = weight > 0.0 ? direction / weight : glm::dvec3(atNormal.x, 0.0, atNormal.z);
          const double R = std::min(1.0, glm::length(m));
          const glm::dvec3 unit = R > 1e-9 ? m / R : glm::dvec3(0, 0, 1);
          dir[0] = float(unit.x), dir[1] = float(unit.z), dir[2] = float(0.5 * std::log2(1.0 + exponent * (1.0 - R)));
        }
      }
    }
  });
}

}  // namespace

LobeAlbedoTable tabulateLobeAlbedo(const LafortuneBrdf& brdf, int size, int layers) {
  if (size < 2 || layers < 1) throw std::invalid_argument("tabulateLobeAlbedo: needs at least 2 samples and 1 layer");
  LobeAlbedoTable t;
  t.size = size;
  t.layers = layers;
  t.rgba.assign(std::size_t(t.rows() * size * 4), 0.0f);
  // Midpoint rule in (theta, phi) over the hemisphere, phi in [0, pi] twice (the lobes are even in phi):
  // 64 x 64 samples keep the sharpest skin lobe (n = 64, about 7 degrees wide) within a percent.
  constexpr int kTheta = 64, kPhi = 64;
  const float dTheta = 0.5f * kPi / kTheta, dPhi = kPi / kPhi;
  std::vector<float> sinTheta(kTheta), cosTheta(kTheta), cosPhi(kPhi);
  for (int a = 0; a < kTheta; ++a) {
    sinTheta[std::size_t(a)] = std::sin((float(a) + 0.5f) * dTheta);
    cosTheta[std::size_t(a)] = std::cos((float(a) + 0.5f) * dTheta);
  }
  for (int b = 0; b < kPhi; ++b) cosPhi[std::size_t(b)] = std::cos((float(b) + 0.5f) * dPhi);
  parallelFor(cv::Range(0, size), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      const float vz = float(k) / float(size - 1), vxy = std::sqrt(std::max(0.0f, 1.0f - vz * vz));
      for (int lobe = 0; lobe < 3; ++lobe) {
        const LafortuneLobe& l = brdf.lobes[std::size_t(lobe)];
        glm::dvec3 sum(0.0);
        for (int a = 0; a < kTheta; ++a) {
          const float zz = cosTheta[std::size_t(a)] * vz, weight = cosTheta[std::size_t(a)] * sinTheta[std::size_t(a)];
          for (int b = 0; b < kPhi; ++b) {
            const float xy = sinTheta[std::size_t(a)] * cosPhi[std::size_t(b)] * vxy;
            for (int c = 0; c < 3; ++c) {
              const float base = l.cxy[c] * xy + l.cz[c] * zz;
              if (base > 0.0f) sum[c] += double(std::exp2(l.n[c] * std::log2(base)) * weight);
            }
          }
        }
        const glm::dvec3 a = sum * double(2.0f * dTheta * dPhi);
        float* out = tableRow(t, lobe * layers, k);
        out[0] = float(a.x), out[1] = float(a.y), out[2] = float(a.z);
      }
    }
  });
  spreadLobeAlbedo(t, brdf);
  return t;
}

namespace {

// Bilinear in (cosView, layer) within the `layers` rows from `firstRow`.
glm::vec3 readLayers(const LobeAlbedoTable& t, int firstRow, float cosView, float spread) {
  const float x = std::clamp(cosView, 0.0f, 1.0f) * float(t.size - 1);
  const int x0 = std::min(int(x), t.size - 2);
  const float f = x - float(x0);
  auto row = [&](int layer) {
    const float* a = &t.rgba[std::size_t(((firstRow + layer) * t.size + x0) * 4)];
    return glm::mix(glm::vec3(a[0], a[1], a[2]), glm::vec3(a[4], a[5], a[6]), f);
  };
  if (t.layers == 1) return row(0);
  const float y = std::clamp(spread, 0.0f, 1.0f) * float(t.layers - 1);
  const int y0 = std::min(int(y), t.layers - 2);
  return glm::mix(row(y0), row(y0 + 1), y - float(y0));
}

}  // namespace

glm::vec3 LobeAlbedoTable::at(int lobe, float cosView, float spread) const { return readLayers(*this, lobe * layers, cosView, spread); }

glm::vec3 LobeAlbedoTable::direction(int lobe, float cosView, float spread) const {
  return readLayers(*this, (3 + lobe) * layers, cosView, spread);
}

glm::vec3 lobeLookupDirection(const LafortuneLobe& lobe, const glm::vec3& v, const glm::vec3& n) {
  const float vz = std::max(glm::dot(n, v), 0.0f);
  const glm::vec3 w = lobe.cxy.y * (v - vz * n) + lobe.cz.y * vz * n;
  const float wn = glm::dot(w, n), len = glm::length(w);
  if (len < 1e-6f) return n;
  return glm::normalize(w - wn * n + std::max(wn, 0.05f * len) * n);
}

glm::vec3 environmentRadiance(const PrefilteredEnvironment& env, const LobeAlbedoTable& table, const LafortuneBrdf& brdf,
                              const glm::vec3& albedo, float diffuseScale, const glm::vec3& v, const glm::vec3& n) {
  glm::vec3 c = albedo * (diffuseScale / kPi) * irradianceAt(env.irradianceSH, n);
  const float vz = std::max(glm::dot(n, v), 0.0f);
  const int levels = int(env.levels.size());
  for (int i = 0; i < 3; ++i) {
    const LafortuneLobe& l = brdf.lobes[std::size_t(i)];
    const float exponent = (l.n.x + l.n.y + l.n.z) / 3.0f;
    c += table.at(i, vz) * samplePrefiltered(env, lobeLookupDirection(l, v, n), levelForExponent(exponent, levels));
  }
  return c;
}

}  // namespace skg
