#include "PhotometricStereo.h"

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

// Solves the 3x3 symmetric system A g = b (A given as its 6 upper entries).
// Returns false when A is (nearly) singular.
bool solveSym3(const double a[6], const double b[3], double g[3]) {
  const double a00 = a[0], a01 = a[1], a02 = a[2], a11 = a[3], a12 = a[4], a22 = a[5];
  const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
  const double det = a00 * c00 + a01 * c01 + a02 * c02;
  const double scale = a00 + a11 + a22;
  if (!(std::abs(det) > 1e-9 * scale * scale * scale)) return false;
  const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
  const double inv = 1.0 / det;
  g[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) * inv;
  g[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) * inv;
  g[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) * inv;
  return true;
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
  // Scratch for the robust solver, kept per worker so no pixel allocates.
  std::vector<unsigned char> valid, next;
  std::vector<int> order;
  std::vector<float> resid, inliers;
};

bool fitPixel(const PixelSamples& s, double g[3], double* rms) {
  double a[6] = {0, 0, 0, 0, 0, 0}, b[3] = {0, 0, 0}, ss = 0;
  int count = 0;
  for (std::size_t i = 0; i < s.I.size(); ++i) {
    if (!s.use[i]) continue;
    const glm::vec3& l = s.L[i];
    const double v = s.I[i];
    a[0] += l.x * l.x;
    a[1] += l.x * l.y;
    a[2] += l.x * l.z;
    a[3] += l.y * l.y;
    a[4] += l.y * l.z;
    a[5] += l.z * l.z;
    b[0] += l.x * v;
    b[1] += l.y * v;
    b[2] += l.z * v;
    ss += v * v;
    ++count;
  }
  if (count < 3 || !solveSym3(a, b, g)) return false;
  if (rms) *rms = std::sqrt(std::max(0.0, ss - (b[0] * g[0] + b[1] * g[1] + b[2] * g[2])) / count);
  return true;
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
// and the unsolved pixels of the mask filled from their neighbours.
void finishResult(const PhotoSetValue& p, PhotometricResult& r) {
  const cv::Mat region = maskOrAll(p);
  cv::Mat solved;
  cv::compare(r.albedo, 0.0, solved, cv::CMP_GT);
  solved &= r.mask;
  r.mask = solved;
  if (p.channels() == 3) fitColourAlbedo(p, r, nullptr);
  r.confidence = fitConfidence(r.residual, r.albedo, solved);
  r.filled = inpaintNormals(r.normals, solved, region);
  fillFromNeighbours(r.albedo, solved, region);
  r.mask = region;
}

}  // namespace

PhotometricResult solveLeastSquares(const PhotoSetValue& p) {
  const std::vector<cv::Mat> gray = grayPhotos(p);
  PhotometricResult r = anyPointLight(p) ? perPixelSolve(p, gray, [](const PixelSamples& s, double g[3], double* rms) {
    return fitPixel(s, g, rms);
  })
                                         : leastSquaresDirectional(p, gray);
  finishResult(p, r);
  return r;
}

namespace {

// The common case, a rig of up to 12 directional lights: tabulated subset
// inverses, no allocation per pixel.
PhotometricResult robustDirectional(const PhotoSetValue& p, const std::vector<cv::Mat>& gray, const RobustOptions& o) {
  std::vector<glm::vec3> L;
  for (const PhotoLight& l : p.lights()) L.push_back(glm::normalize(l.direction));
  const RobustPixelSolver solver(L, o);
  const int n = solver.lightCount();
  PhotometricResult r;
  r.mask = maskOrAll(p);
  r.normals = cv::Mat(p.size(), CV_32FC3);
  r.albedo = cv::Mat(p.size(), CV_32FC1);
  r.residual = cv::Mat(p.size(), CV_32FC1);
  skg::parallelFor(cv::Range(0, p.size().height), [&](const cv::Range& rows) {
    float I[SubsetInverses::kMaxLights];
    std::vector<const float*> src(n);
    for (int y = rows.start; y < rows.end; ++y) {
      for (int i = 0; i < n; ++i) src[i] = gray[i].ptr<float>(y);
      unsigned char* mk = r.mask.ptr<unsigned char>(y);
      float* nrm = r.normals.ptr<float>(y);
      float* alb = r.albedo.ptr<float>(y);
      float* res = r.residual.ptr<float>(y);
      for (int x = 0; x < p.size().width; ++x) {
        float g[3], rms = 0;
        bool ok = mk[x] != 0;
        if (ok) {
          for (int i = 0; i < n; ++i) I[i] = src[i][x];
          ok = solver.solve(I, g, &rms);
          if (!ok) mk[x] = 0;
        }
        const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if (ok && len2 > 1e-24f) {
          const float inv = 1.0f / std::sqrt(len2);
          nrm[3 * x] = g[0] * inv;
          nrm[3 * x + 1] = g[1] * inv;
          nrm[3 * x + 2] = g[2] * inv;
          alb[x] = len2 * inv;
          res[x] = rms;
        } else {
          nrm[3 * x] = nrm[3 * x + 1] = 0.0f;
          nrm[3 * x + 2] = 1.0f;
          alb[x] = 0.0f;
          res[x] = 0.0f;
        }
      }
    }
  });
  return r;
}

}  // namespace

PhotometricResult solveRobust(const PhotoSetValue& p, const RobustOptions& o) {
  const std::vector<cv::Mat> gray = grayPhotos(p);
  const int n = static_cast<int>(gray.size());
  if (n <= SubsetInverses::kMaxLights && !anyPointLight(p)) {
    PhotometricResult r = robustDirectional(p, gray, o);
    finishResult(p, r);
    return r;
  }
  struct Robust {
    const RobustOptions& o;
    int n;
    double cosHighlight;
    bool solve(PixelSamples& s, double g[3], double* rms) const {
      std::vector<unsigned char>& valid = s.valid;
      valid.resize(n);
      int nValid = 0;
      for (int i = 0; i < n; ++i) {
        valid[i] = s.I[i] < o.saturation;
        nValid += valid[i];
      }
      // 1. Trimmed start: drop the darkest and brightest valid samples by rank.
      std::vector<int>& order = s.order;
      order.clear();
      for (int i = 0; i < n; ++i)
        if (valid[i]) order.push_back(i);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return s.I[a] < s.I[b]; });
      const int dark = static_cast<int>(o.initialDarkFraction * nValid);
      const int bright = static_cast<int>(o.initialBrightFraction * nValid);
      s.use.assign(n, 0);
      int kept = 0;
      for (int k = dark; k < nValid - bright; ++k) {
        s.use[order[k]] = 1;
        ++kept;
      }
      if (kept < o.minSamples) s.use = valid;
      if (!fitPixel(s, g, rms)) return false;
      // 2. Classify every sample against the current fit and re-solve on the inliers.
      std::vector<float>& resid = s.resid;
      std::vector<float>& inl = s.inliers;
      std::vector<unsigned char>& next = s.next;
      resid.resize(n);
      next.resize(n);
      for (int it = 0; it < o.iterations; ++it) {
        const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (!(len > 1e-12)) return false;
        const glm::dvec3 nrm(g[0] / len, g[1] / len, g[2] / len);
        inl.clear();
        for (int i = 0; i < n; ++i) {
          const glm::dvec3 l(s.L[i]);
          const double ll = glm::length(l);
          const double shade = glm::dot(nrm, l) / std::max(1e-12, ll);
          resid[i] = static_cast<float>(s.I[i] - len * std::max(0.0, glm::dot(nrm, l)));
          bool ok = valid[i] && shade > o.shadowCosine;
          if (ok && cosHighlight < 1.0) {
            const glm::dvec3 h = glm::normalize(l / ll + glm::dvec3(0, 0, 1));
            if (glm::dot(nrm, h) > cosHighlight) ok = false;
          }
          next[i] = ok;
          if (ok) inl.push_back(std::abs(resid[i]));
        }
        if (static_cast<int>(inl.size()) < o.minSamples) return false;
        std::nth_element(inl.begin(), inl.begin() + inl.size() / 2, inl.end());
        // Robust scale: MAD of the usable samples, floored at 1 % of the albedo
        // so clean pixels keep all their samples.
        const double sigma = std::max(1.4826 * inl[inl.size() / 2], 0.01 * len);
        int count = 0;
        for (int i = 0; i < n; ++i) {
          next[i] = next[i] && std::abs(resid[i]) <= o.outlierScale * sigma;
          count += next[i];
        }
        if (count < o.minSamples) return false;
        if (next == s.use) break;
        s.use = next;
        if (!fitPixel(s, g, rms)) return false;
      }
      return true;
    }
  } robust{o, n, o.highlightHalfAngleDeg > 0 ? std::cos(o.highlightHalfAngleDeg * CV_PI / 180.0) : 2.0};
  PhotometricResult r = perPixelSolve(p, gray, [&](PixelSamples& s, double g[3], double* rms) { return robust.solve(s, g, rms); });
  finishResult(p, r);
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
