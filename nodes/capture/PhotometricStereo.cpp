#include "PhotometricStereo.h"

#include "FalloffCalibration.h"
#include "NormalInpainting.h"
#include "RobustPixel.h"
#include "nodes/common/Parallel.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace skg {
namespace {

bool anyPointLight(const PhotoSetValue& p) {
  return std::any_of(p.lights().begin(), p.lights().end(), [](const PhotoLight& l) { return l.isPoint; });
}

// Luma of RGB photos (BT.601) drives the normal; gray photos are used as they are.
std::vector<cv::Mat> grayPhotos(const PhotoSetValue& p) {
  if (p.channels() == 1) return p.images();
  std::vector<cv::Mat> out;
  for (const cv::Mat& im : p.images()) {
    cv::Mat g;
    cv::transform(im, g, cv::Matx13f(0.299f, 0.587f, 0.114f));
    out.push_back(g);
  }
  return out;
}

cv::Mat maskOrAll(const PhotoSetValue& p) {
  return p.mask().empty() ? cv::Mat(p.size(), CV_8UC1, cv::Scalar(255)) : p.mask().clone();
}

// Albedo per colour channel given the normals: rho_c = sum I_c s / sum s^2
// with s = max(0, n.L) over the samples a fit used (weights 0/1 in `used`).
void fitColourAlbedo(const PhotoSetValue& p, PhotometricResult& r, const std::vector<cv::Mat>* used) {
  const int n = static_cast<int>(p.images().size());
  r.albedo = cv::Mat(p.size(), CV_32FC3, cv::Scalar::all(0));
  skg::parallelFor(cv::Range(0, p.size().height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec3f* nrm = r.normals.ptr<cv::Vec3f>(y);
      const unsigned char* m = r.mask.ptr<unsigned char>(y);
      cv::Vec3f* out = r.albedo.ptr<cv::Vec3f>(y);
      for (int x = 0; x < p.size().width; ++x) {
        if (!m[x]) continue;
        double num[3] = {0, 0, 0}, den = 0;
        for (int i = 0; i < n; ++i) {
          if (used && !(*used)[i].at<unsigned char>(y, x)) continue;
          float fall = 1.0f;
          const glm::vec3 L = lightAt(p.lights()[i], float(x), float(y), p.size(), &fall);
          const double s = std::max(0.0f, nrm[x][0] * L.x + nrm[x][1] * L.y + nrm[x][2] * L.z) * fall;
          const cv::Vec3f I = p.images()[i].at<cv::Vec3f>(y, x);
          for (int c = 0; c < 3; ++c) num[c] += I[c] * s;
          den += s * s;
        }
        if (den > 0)
          for (int c = 0; c < 3; ++c) out[x][c] = static_cast<float>(num[c] / den);
      }
    }
  });
}

void finishPixel(const double g[3], float* normal, float& albedo) {
  const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (len > 1e-12) {
    normal[0] = static_cast<float>(g[0] / len);
    normal[1] = static_cast<float>(g[1] / len);
    normal[2] = static_cast<float>(g[2] / len);
    albedo = static_cast<float>(len);
  } else {
    normal[0] = normal[1] = 0.0f;
    normal[2] = 1.0f;
    albedo = 0.0f;
  }
}

// One pass over the photos with the shared pseudo-inverse: per row, accumulate
// b = L^T I and |I|^2 in vectorisable loops, then g = (L^T L)^-1 b and the
// residual |I - L g|^2 = |I|^2 - b.g without a second pass.
PhotometricResult leastSquaresDirectional(const PhotoSetValue& p, const std::vector<cv::Mat>& gray) {
  const int n = static_cast<int>(gray.size());
  const cv::Size size = p.size();
  cv::Matx33d LtL = cv::Matx33d::zeros();
  std::vector<glm::vec3> L(n);
  for (int i = 0; i < n; ++i) {
    L[i] = glm::normalize(p.lights()[i].direction);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) LtL(a, b) += double(L[i][a]) * L[i][b];
  }
  const cv::Matx33d M = LtL.inv(cv::DECOMP_SVD);
  const float m[9] = {float(M(0, 0)), float(M(0, 1)), float(M(0, 2)), float(M(1, 0)), float(M(1, 1)),
                      float(M(1, 2)), float(M(2, 0)), float(M(2, 1)), float(M(2, 2))};
  PhotometricResult r;
  r.mask = maskOrAll(p);
  r.normals = cv::Mat(size, CV_32FC3);
  r.albedo = cv::Mat(size, CV_32FC1);
  r.residual = cv::Mat(size, CV_32FC1);
  // Rows in parallel; each row in chunks that keep the four accumulators and
  // the chunk's inputs in L1 while every light is added.
  constexpr int kChunk = 256;
  const float invN = 1.0f / float(n);
  skg::parallelFor(cv::Range(0, size.height), [&](const cv::Range& rows) {
    alignas(64) float bx[kChunk], by[kChunk], bz[kChunk], ss[kChunk];
    for (int y = rows.start; y < rows.end; ++y) {
      const unsigned char* mkRow = r.mask.ptr<unsigned char>(y);
      float* nrmRow = r.normals.ptr<float>(y);
      float* albRow = r.albedo.ptr<float>(y);
      float* resRow = r.residual.ptr<float>(y);
      for (int x0 = 0; x0 < size.width; x0 += kChunk) {
        const int len = std::min(kChunk, size.width - x0);
        {
          const float* I = gray[0].ptr<float>(y) + x0;
          const float lx = L[0].x, ly = L[0].y, lz = L[0].z;
          for (int x = 0; x < len; ++x) {
            const float v = I[x];
            bx[x] = lx * v;
            by[x] = ly * v;
            bz[x] = lz * v;
            ss[x] = v * v;
          }
        }
        for (int i = 1; i < n; ++i) {
          const float* I = gray[i].ptr<float>(y) + x0;
          const float lx = L[i].x, ly = L[i].y, lz = L[i].z;
          for (int x = 0; x < len; ++x) {
            const float v = I[x];
            bx[x] += lx * v;
            by[x] += ly * v;
            bz[x] += lz * v;
            ss[x] += v * v;
          }
        }
        const unsigned char* mk = mkRow + x0;
        float* nrm = nrmRow + 3 * x0;
        float* alb = albRow + x0;
        float* res = resRow + x0;
        // Branch-free so the compiler vectorises it: invalid pixels select
        // (0, 0, 1) and zero albedo instead of skipping.
        const float m0 = m[0], m1 = m[1], m2 = m[2], m3 = m[3], m4 = m[4], m5 = m[5], m6 = m[6], m7 = m[7], m8 = m[8];
        for (int x = 0; x < len; ++x) {
          const float gx = m0 * bx[x] + m1 * by[x] + m2 * bz[x];
          const float gy = m3 * bx[x] + m4 * by[x] + m5 * bz[x];
          const float gz = m6 * bx[x] + m7 * by[x] + m8 * bz[x];
          const float len2 = gx * gx + gy * gy + gz * gz;
          const float e2 = ss[x] - (bx[x] * gx + by[x] * gy + bz[x] * gz);
          const float inv = 1.0f / std::sqrt(std::max(len2, 1e-30f));
          const float inside = static_cast<float>(mk[x] != 0);
          const float ok = inside * static_cast<float>(len2 > 1e-24f);
          nrm[3 * x] = ok * gx * inv;
          nrm[3 * x + 1] = ok * gy * inv;
          nrm[3 * x + 2] = ok * gz * inv + (1.0f - ok);
          alb[x] = ok * len2 * inv;
          res[x] = inside * std::sqrt(std::max(0.0f, e2) * invN);
        }
      }
    }
  });
  return r;
}

// Per-pixel normal equations, for point lights (each pixel sees its own
// directions) and for the robust solver's per-pixel sample weights.
struct PixelSamples {
  std::vector<glm::vec3> L;    // falloff folded in
  std::vector<float> I;
  std::vector<unsigned char> use;
};

bool fitPixel(const PixelSamples& s, double g[3], double* rms) {
  return fitNormalEquations(static_cast<int>(s.I.size()), s.L.data(), s.I.data(), s.use.data(), g, rms);
}

void gatherPixel(const PhotoSetValue& p, const std::vector<cv::Mat>& gray, int x, int y, PixelSamples& s) {
  const int n = static_cast<int>(gray.size());
  s.L.resize(n);
  s.I.resize(n);
  s.use.assign(n, 1);
  for (int i = 0; i < n; ++i) {
    float fall = 1.0f;
    const glm::vec3 dir = lightAt(p.lights()[i], float(x), float(y), p.size(), &fall);  // sets fall: sequence it first
    s.L[i] = dir * fall;
    s.I[i] = gray[i].at<float>(y, x);
  }
}

template <class PerPixel>
PhotometricResult perPixelSolve(const PhotoSetValue& p, const std::vector<cv::Mat>& gray, PerPixel solve) {
  PhotometricResult r;
  r.mask = maskOrAll(p);
  r.normals = cv::Mat(p.size(), CV_32FC3, cv::Scalar(0, 0, 1));
  r.albedo = cv::Mat(p.size(), CV_32FC1, cv::Scalar(0));
  r.residual = cv::Mat(p.size(), CV_32FC1, cv::Scalar(0));
  skg::parallelFor(cv::Range(0, p.size().height), [&](const cv::Range& rows) {
    PixelSamples s;
    for (int y = rows.start; y < rows.end; ++y) {
      unsigned char* mk = r.mask.ptr<unsigned char>(y);
      for (int x = 0; x < p.size().width; ++x) {
        if (!mk[x]) continue;
        gatherPixel(p, gray, x, y, s);
        double g[3], rms = 0;
        if (!solve(s, g, &rms)) {
          mk[x] = 0;
          continue;
        }
        finishPixel(g, r.normals.ptr<float>(y) + 3 * x, r.albedo.ptr<float>(y)[x]);
        r.residual.at<float>(y, x) = static_cast<float>(rms);
      }
    }
  });
  return r;
}

}  // namespace

glm::vec3 lightAt(const PhotoLight& light, float px, float py, cv::Size size, float* falloff) {
  if (!light.isPoint) {
    if (falloff) *falloff = 1.0f;
    return light.direction;
  }
  const float w = static_cast<float>(size.width);
  const glm::vec3 X((px + 0.5f - 0.5f * w) / w, (0.5f * size.height - py - 0.5f) / w, 0.0f);
  const glm::vec3 d = light.position - X;
  const float d2 = glm::dot(d, d);
  // Fall-off relative to the light's distance from the image centre, so the
  // intensity in lights.json is the one at the centre of the mold.
  if (falloff) *falloff = glm::dot(light.position, light.position) / d2;
  return d / std::sqrt(d2);
}

namespace {

// What both solvers end with: colour albedo where solved, the confidence,
// the unsolved pixels of the mask filled from their neighbours and, when
// asked, the unreliable ones regularised.
void finishResult(const PhotoSetValue& p, PhotometricResult& r, bool regularize) {
  const cv::Mat region = maskOrAll(p);
  cv::Mat solved;
  cv::compare(r.albedo, 0.0, solved, cv::CMP_GT);
  solved &= r.mask;
  r.mask = solved;
  if (p.channels() == 3) fitColourAlbedo(p, r, nullptr);
  r.confidence = fitConfidence(r.residual, r.albedo, solved, r.samplesUsed);
  r.filled = inpaintNormals(r.normals, solved, region);
  fillFromNeighbours(r.albedo, solved, region);
  if (regularize) r.regularized = regularizeUnreliable(r.normals, r.confidence, region);
  r.mask = region;
}

}  // namespace

PhotometricResult solveLeastSquares(const PhotoSetValue& p) {
  const std::vector<cv::Mat> gray = grayPhotos(p);
  PhotometricResult r = anyPointLight(p) ? perPixelSolve(p, gray, [](const PixelSamples& s, double g[3], double* rms) {
    return fitPixel(s, g, rms);
  })
                                         : leastSquaresDirectional(p, gray);
  finishResult(p, r, false);
  return r;
}

namespace {

void allocateRobust(const PhotoSetValue& p, PhotometricResult& r) {
  r.mask = maskOrAll(p);
  r.normals = cv::Mat(p.size(), CV_32FC3);
  r.albedo = cv::Mat(p.size(), CV_32FC1);
  r.residual = cv::Mat(p.size(), CV_32FC1);
  r.samplesUsed = cv::Mat(p.size(), CV_8UC1, cv::Scalar(0));
}

// Writes one pixel's fit (or the unsolved marker: flat, albedo 0, out of the mask).
void storePixel(PhotometricResult& r, int x, int y, bool ok, const float g[3], const PixelFit& fit) {
  float* nrm = r.normals.ptr<float>(y) + 3 * x;
  const float len2 = ok ? g[0] * g[0] + g[1] * g[1] + g[2] * g[2] : 0.0f;
  if (len2 > 1e-24f) {
    const float inv = 1.0f / std::sqrt(len2);
    for (int c = 0; c < 3; ++c) nrm[c] = g[c] * inv;
    r.albedo.ptr<float>(y)[x] = len2 * inv;
    r.residual.ptr<float>(y)[x] = fit.rms;
    r.samplesUsed.ptr<unsigned char>(y)[x] = static_cast<unsigned char>(std::min(fit.used, 255));
  } else {
    nrm[0] = nrm[1] = 0.0f;
    nrm[2] = 1.0f;
    r.albedo.ptr<float>(y)[x] = 0.0f;
    r.residual.ptr<float>(y)[x] = 0.0f;
    r.mask.ptr<unsigned char>(y)[x] = 0;
  }
}

// The common case, a rig of up to 12 directional lights: tabulated subset
// inverses, no allocation per pixel.
void robustDirectional(const PhotoSetValue& p, const std::vector<cv::Mat>& gray, const RobustOptions& o, float gamma, PhotometricResult& r) {
  std::vector<glm::vec3> L;
  for (const PhotoLight& l : p.lights()) L.push_back(glm::normalize(l.direction));
  const RobustPixelSolver solver(L, o, gamma);
  const int n = solver.lightCount();
  constexpr int W = RobustPixelSolver::kLanes;
  skg::parallelFor(cv::Range(0, p.size().height), [&](const cv::Range& rows) {
    float I[SubsetInverses::kMaxLights * W] = {}, g[3 * W];
    PixelFit fit[W];
    bool ok[W];
    int xs[W];
    std::vector<const float*> src(n);
    for (int y = rows.start; y < rows.end; ++y) {
      for (int i = 0; i < n; ++i) src[i] = gray[i].ptr<float>(y);
      const unsigned char* mk = r.mask.ptr<unsigned char>(y);
      // The row's masked pixels, W at a time; the rest are written unsolved.
      int lanes = 0;
      const auto flush = [&] {
        solver.solveLanes(I, lanes, g, fit, ok);
        for (int k = 0; k < lanes; ++k) storePixel(r, xs[k], y, ok[k], g + 3 * k, fit[k]);
        lanes = 0;
      };
      for (int x = 0; x < p.size().width; ++x) {
        if (!mk[x]) {
          storePixel(r, x, y, false, g, fit[0]);
          continue;
        }
        for (int i = 0; i < n; ++i) I[i * W + lanes] = src[i][x];
        xs[lanes++] = x;
        if (lanes == W) flush();
      }
      if (lanes) flush();
    }
  });
}

// Any other rig: per-pixel light vectors (point lights), any count.
void robustGeneral(const PhotoSetValue& p, const std::vector<cv::Mat>& gray, const RobustOptions& o, float gamma, PhotometricResult& r) {
  const GeneralPixelSolver solver(o, gamma);
  skg::parallelFor(cv::Range(0, p.size().height), [&](const cv::Range& rows) {
    PixelSamples s;
    GeneralPixelSolver::Scratch scratch;
    for (int y = rows.start; y < rows.end; ++y) {
      const unsigned char* mk = r.mask.ptr<unsigned char>(y);
      for (int x = 0; x < p.size().width; ++x) {
        float g[3] = {0, 0, 0};
        PixelFit fit;
        bool ok = mk[x] != 0;
        if (ok) {
          gatherPixel(p, gray, x, y, s);
          ok = solver.solve(static_cast<int>(s.I.size()), s.L.data(), s.I.data(), scratch, g, &fit);
        }
        storePixel(r, x, y, ok, g, fit);
      }
    }
  });
}

// The calibration's pixels: the mask on a regular stride, about `target` of
// them; for the fast rig their shared unit directions instead of per-pixel ones.
CalibrationSamples calibrationSamples(const PhotoSetValue& p, const std::vector<cv::Mat>& gray, const cv::Mat& mask, int target, bool directional) {
  CalibrationSamples c;
  c.lights = static_cast<int>(gray.size());
  if (directional)
    for (const PhotoLight& l : p.lights()) c.directional.push_back(glm::normalize(l.direction));
  const int inside = cv::countNonZero(mask);
  if (inside == 0) return c;
  const int stride = std::max(1, static_cast<int>(std::sqrt(double(inside) / target)));
  PixelSamples s;
  for (int y = stride / 2; y < mask.rows; y += stride)
    for (int x = stride / 2; x < mask.cols; x += stride) {
      if (!mask.at<unsigned char>(y, x)) continue;
      gatherPixel(p, gray, x, y, s);
      if (!directional) c.L.insert(c.L.end(), s.L.begin(), s.L.end());
      c.I.insert(c.I.end(), s.I.begin(), s.I.end());
    }
  return c;
}

}  // namespace

PhotometricResult solveRobust(const PhotoSetValue& p, const RobustOptions& o) {
  const std::vector<cv::Mat> gray = grayPhotos(p);
  const int n = static_cast<int>(gray.size());
  const bool fast = n <= SubsetInverses::kMaxLights && !anyPointLight(p);
  PhotometricResult r;
  allocateRobust(p, r);
  double gamma = o.falloffExponent;
  if (!(gamma > 0)) {
    // A thousand or two pixels tell the material's exponent (fewer leave the
    // criterion noisy on a near-Lambertian object); with many lights each costs more.
    gamma = calibrateFalloffExponent(calibrationSamples(p, gray, r.mask, fast ? 2000 : 1000, fast), o).exponent;
  }
  r.falloffExponent = gamma;
  if (fast)
    robustDirectional(p, gray, o, float(gamma), r);
  else
    robustGeneral(p, gray, o, float(gamma), r);
  finishResult(p, r, o.regularizeUnreliable);
  return r;
}

double meanAngularErrorDeg(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  double sum = 0;
  std::size_t count = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      if (!mask.empty() && !mask.at<unsigned char>(y, x)) continue;
      const cv::Vec3d u = a.at<cv::Vec3f>(y, x), v = b.at<cv::Vec3f>(y, x);
      sum += std::atan2(cv::norm(u.cross(v)), u.dot(v));
      ++count;
    }
  return count ? sum / count * 180.0 / CV_PI : 0.0;
}

}  // namespace skg
