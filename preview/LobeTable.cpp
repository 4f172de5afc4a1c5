#include "LobeTable.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <opencv2/core.hpp>

#include "NormalVariance.h"
#include "nodes/common/Parallel.h"

namespace skg {

float lobeSpread(float cxy, float cz) {
  const float a = 0.5f * (cxy + cz), b = 0.5f * (cz - cxy);
  const float w = std::abs(a) + std::abs(b);
  return w > 0.0f ? (2.0f * b / w) * (2.0f * b / w) : 0.0f;
}

float lobeTableLayerVariance(int layer, int layers) {
  if (layers <= 1) return 0.0f;
  return decodeNormalVariance(float(layer) / float(layers - 1));
}

namespace {

// The summed lobes of one channel at the table's two cosines (LobeTable.h).
float lobeSum(const LafortuneBrdf& brdf, int ch, float cosine, float mirror) {
  const float zz = 0.5f * (cosine + mirror), xy = 0.5f * (cosine - mirror);
  float f = 0.0f;
  for (const LafortuneLobe& l : brdf.lobes) {
    const float base = l.cxy[ch] * xy + l.cz[ch] * zz;
    if (base > 0.0f) f += std::exp2(l.n[ch] * std::log2(base));
  }
  return f;
}

float storedLog2(float f) { return f > 0.0f ? std::max(std::log2(f), kLobeTableFloorLog2) : kLobeTableFloorLog2; }

// I0(x) exp(-x), the exponentially scaled modified Bessel function of order
// 0 (Abramowitz and Stegun 9.8.1 and 9.8.2, relative error below 2e-7).
double besselI0Scaled(double x) {
  if (x <= 3.75) {
    const double t = (x / 3.75) * (x / 3.75);
    return std::exp(-x) * (1.0 + t * (3.5156229 + t * (3.0899424 + t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813))))));
  }
  const double t = 3.75 / x;
  return (0.39894228 + t * (0.01328592 + t * (0.00225319 + t * (-0.00157565 + t * (0.00916281 + t * (-0.02057706 + t * (0.02635537 + t * (-0.01647633 + t * 0.00392377)))))))) /
         std::sqrt(x);
}

// The angles at which the lobes are sampled for the convolution: uniform in
// angle (the table's rows are uniform in cosine, 7 degrees apart next to the
// mirror direction, where skin's sharp lobe is 7 degrees wide).
constexpr int kConvolutionAngles = 128;
// The widened layers vary slowly along u.v (their log2 is nearly linear in
// it, within 1e-3 between these columns for skin's sharp lobe): they are
// convolved at this many columns and interpolated to the table's.
constexpr int kLayerColumns = 32;

// The weights over the sampled angles t' of a von Mises-Fisher kernel of
// concentration kappa about a direction at angle t, for functions of the
// angle alone: I0(k sin t sin t') exp(k cos t cos t') sin t', normalised to
// 1 (scaled by exp(-k) to stay finite). Weights below 1e-7 of the largest are 0.
void vonMisesFisherWeights(double t, double kappa, std::vector<double>& weights) {
  const double dAngle = 3.14159265358979 / kConvolutionAngles;
  weights.resize(kConvolutionAngles);
  double total = 0.0, largest = 0.0;
  for (int j = 0; j < kConvolutionAngles; ++j) {
    const double tj = (double(j) + 0.5) * dAngle;
    const double w = besselI0Scaled(kappa * std::sin(t) * std::sin(tj)) * std::exp(kappa * (std::cos(t - tj) - 1.0)) * std::sin(tj);
    weights[std::size_t(j)] = w;
    total += w;
    largest = std::max(largest, w);
  }
  for (double& w : weights) w = w < 1e-7 * largest ? 0.0 : w / total;
}

// The kernels of every widened layer's rows (they depend on the table's
// shape only, not on the BRDF): built once per shape, then shared.
struct LayerKernels {
  std::vector<float> weights;  // (layers - 1) x size x kConvolutionAngles
  std::vector<std::pair<int, int>> spans;  // per layer and row: the angles with a non-zero weight
};

const LayerKernels& layerKernels(int size, int layers) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::unique_ptr<LayerKernels>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<LayerKernels>& k = cache[{size, layers}];
  if (k) return *k;
  k = std::make_unique<LayerKernels>();
  k->weights.assign(std::size_t(layers - 1) * size * kConvolutionAngles, 0.0f);
  k->spans.assign(std::size_t(layers - 1) * size, {0, 0});
  const double step = 2.0 / double(size - 1);
  skg::parallelFor(cv::Range(0, (layers - 1) * size), [&](const cv::Range& rows) {
    std::vector<double> w;
    for (int lr = rows.start; lr < rows.end; ++lr) {
      const int layer = 1 + lr / size, r = lr % size;
      vonMisesFisherWeights(std::acos(std::clamp(-1.0 + step * double(r), -1.0, 1.0)), 0.25 * spreadConcentration(double(lobeTableLayerVariance(layer, layers))), w);
      int first = kConvolutionAngles, last = 0;
      for (int j = 0; j < kConvolutionAngles; ++j) {
        k->weights[std::size_t(lr) * kConvolutionAngles + j] = float(w[std::size_t(j)]);
        if (w[std::size_t(j)] != 0.0) first = std::min(first, j), last = j + 1;
      }
      k->spans[std::size_t(lr)] = {first, std::max(first, last)};
    }
  });
  return *k;
}

// Every widened layer: for each row's mirror cosine, its kernel applied to
// the lobes sampled at the kernel's angles (all columns and channels of a
// row at once), then the columns interpolated in log2 to the table's.
void convolveLayers(const std::vector<float>& samples, const LayerKernels& kernels, LobeTable& t) {
  const int size = t.size, width = 3 * kLayerColumns;
  skg::parallelFor(cv::Range(0, (t.layers - 1) * size), [&](const cv::Range& rows) {
    std::vector<float> acc(static_cast<std::size_t>(width)), logs(static_cast<std::size_t>(width));
    for (int lr = rows.start; lr < rows.end; ++lr) {
      const float* w = &kernels.weights[std::size_t(lr) * kConvolutionAngles];
      const auto [first, last] = kernels.spans[std::size_t(lr)];
      std::fill(acc.begin(), acc.end(), 0.0f);
      for (int j = first; j < last; ++j) {
        const float* h = &samples[std::size_t(j) * std::size_t(width)];
        for (int k = 0; k < width; ++k) acc[std::size_t(k)] += w[j] * h[k];
      }
      for (int k = 0; k < width; ++k) logs[std::size_t(k)] = storedLog2(acc[std::size_t(k)]);
      float* row = &t.log2Rgba[(std::size_t(size) + std::size_t(lr)) * size * 4];
      for (int c = 0; c < size; ++c) {
        const float x = float(c) * float(kLayerColumns - 1) / float(size - 1);
        const int x0 = std::min(int(x), kLayerColumns - 2);
        const float f = x - float(x0);
        for (int ch = 0; ch < 3; ++ch) {
          const float a = logs[std::size_t(3 * x0 + ch)], b = logs[std::size_t(3 * (x0 + 1) + ch)];
          row[4 * c + ch] = a + f * (b - a);
        }
      }
    }
  });
}

}  // namespace

LobeTable tabulateLobes(const LafortuneBrdf& brdf, int size, int layers) {
  LobeTable t;
  t.size = size;
  t.layers = std::max(1, layers);
  t.log2Rgba.assign(std::size_t(t.layers) * size * size * 4, 0.0f);
  const float step = 2.0f / float(size - 1);
  skg::parallelFor(cv::Range(0, size), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      const float mirror = -1.0f + step * float(r);
      float* out = &t.log2Rgba[std::size_t(r) * size * 4];
      for (int c = 0; c < size; ++c)
        for (int ch = 0; ch < 3; ++ch) out[4 * c + ch] = storedLog2(lobeSum(brdf, ch, -1.0f + step * float(c), mirror));
    }
  });
  if (t.layers == 1) return t;
  // The lobes at the convolution's angles and the layers' columns, a row's columns and channels together.
  std::vector<float> samples(std::size_t(kConvolutionAngles) * 3 * kLayerColumns);
  const float columnStep = 2.0f / float(kLayerColumns - 1);
  for (int j = 0; j < kConvolutionAngles; ++j) {
    const float mirror = std::cos((float(j) + 0.5f) * 3.14159265f / kConvolutionAngles);
    for (int c = 0; c < kLayerColumns; ++c)
      for (int ch = 0; ch < 3; ++ch) samples[(std::size_t(j) * kLayerColumns + c) * 3 + ch] = lobeSum(brdf, ch, -1.0f + columnStep * float(c), mirror);
  }
  convolveLayers(samples, layerKernels(size, t.layers), t);
  return t;
}

DiffuseSpreadTable tabulateDiffuseSpread(int size, int layers) {
  DiffuseSpreadTable t;
  t.size = size;
  t.layers = std::max(2, layers);
  t.rgba.assign(std::size_t(t.layers) * size * 4, 0.0f);
  std::vector<double> weights;
  for (int layer = 0; layer < t.layers; ++layer)
    for (int i = 0; i < size; ++i) {
      const double cosine = -1.0 + 2.0 * double(i) / double(size - 1);
      const float variance = lobeTableLayerVariance(layer, t.layers);
      double d = std::max(0.0, cosine);
      if (variance > 0.0f) {
        vonMisesFisherWeights(std::acos(cosine), spreadConcentration(double(variance)), weights);
        d = 0.0;
        for (int j = 0; j < kConvolutionAngles; ++j) d += weights[std::size_t(j)] * std::max(0.0, std::cos((double(j) + 0.5) * 3.14159265358979 / kConvolutionAngles));
      }
      float* texel = &t.rgba[(std::size_t(layer) * size + i) * 4];
      texel[0] = texel[1] = texel[2] = float(d);
    }
  return t;
}

glm::vec3 lookUpLobes(const LobeTable& t, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n, float variance) {
  const float cosine = glm::dot(u, v), mirror = 2.0f * glm::dot(u, n) * glm::dot(v, n) - cosine;
  // The sampler's arithmetic: texel space = coordinate * size - 0.5, clamped to the edge.
  const float x = std::clamp((lobeTableScale(t.size) * cosine + 0.5f) * float(t.size) - 0.5f, 0.0f, float(t.size - 1));
  const float y = std::clamp((lobeTableScale(t.size) * mirror + 0.5f) * float(t.size) - 0.5f, 0.0f, float(t.size - 1));
  const float z = t.layers > 1 ? encodeNormalVariance(variance) * float(t.layers - 1) : 0.0f;
  const int x0 = std::min(int(x), t.size - 2), y0 = std::min(int(y), t.size - 2);
  const int z0 = std::min(int(z), std::max(0, t.layers - 2)), z1 = std::min(z0 + 1, t.layers - 1);
  const float fx = x - float(x0), fy = y - float(y0), fz = z - float(z0);
  glm::vec3 f;
  for (int ch = 0; ch < 3; ++ch) {
    auto plane = [&](int layer) {
      auto at = [&](int r, int c) { return t.log2Rgba[((std::size_t(layer) * t.size + r) * t.size + c) * 4 + ch]; };
      const float top = at(y0, x0) + fx * (at(y0, x0 + 1) - at(y0, x0));
      const float bottom = at(y0 + 1, x0) + fx * (at(y0 + 1, x0 + 1) - at(y0 + 1, x0));
      return top + fy * (bottom - top);
    };
    const float a = plane(z0);
    f[ch] = std::exp2(z1 == z0 ? a : a + fz * (plane(z1) - a));
  }
  return f;
}

}  // namespace skg
