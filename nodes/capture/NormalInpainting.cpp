#include "NormalInpainting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

// One level of the pyramid: per pixel the weight-summed value (channels) and the weight.
struct Level {
  cv::Mat sum;     // CV_32FC(n)
  cv::Mat weight;  // CV_32FC1
};

Level halve(const Level& fine) {
  const int w = std::max(1, (fine.sum.cols + 1) / 2), h = std::max(1, (fine.sum.rows + 1) / 2), n = fine.sum.channels();
  Level coarse{cv::Mat(h, w, fine.sum.type(), cv::Scalar::all(0)), cv::Mat(h, w, CV_32FC1, cv::Scalar(0))};
  for (int y = 0; y < fine.sum.rows; ++y) {
    const float* s = fine.sum.ptr<float>(y);
    const float* wt = fine.weight.ptr<float>(y);
    float* cs = coarse.sum.ptr<float>(y / 2);
    float* cw = coarse.weight.ptr<float>(y / 2);
    for (int x = 0; x < fine.sum.cols; ++x) {
      if (wt[x] == 0.0f) continue;
      for (int c = 0; c < n; ++c) cs[(x / 2) * n + c] += s[x * n + c];
      cw[x / 2] += wt[x];
    }
  }
  return coarse;
}

// The level's mean at a fine pixel's position (bilinear over the level's texel centres, only texels with weight).
void sampleMean(const Level& level, double fx, double fy, int n, float* out) {
  const double x = std::clamp(fx, 0.0, double(level.sum.cols - 1)), y = std::clamp(fy, 0.0, double(level.sum.rows - 1));
  const int x0 = int(x), y0 = int(y), x1 = std::min(x0 + 1, level.sum.cols - 1), y1 = std::min(y0 + 1, level.sum.rows - 1);
  const double ax = x - x0, ay = y - y0;
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0}, total = 0;
  const int xs[2] = {x0, x1}, ys[2] = {y0, y1};
  const double wx[2] = {1 - ax, ax}, wy[2] = {1 - ay, ay};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const float w = level.weight.at<float>(ys[j], xs[i]);
      if (w <= 0.0f) continue;
      const double k = wx[i] * wy[j];
      const float* s = level.sum.ptr<float>(ys[j]) + xs[i] * n;
      for (int c = 0; c < n; ++c) acc[c] += k * s[c] / w;
      total += k;
    }
  for (int c = 0; c < n; ++c) out[c] = total > 0 ? float(acc[c] / total) : 0.0f;
}

}  // namespace

int fillFromNeighbours(cv::Mat& image, const cv::Mat& known, const cv::Mat& region, int smoothingIterations) {
  if (image.depth() != CV_32F || image.channels() > 8) throw std::invalid_argument("fillFromNeighbours: a float image of up to 8 channels");
  if (known.type() != CV_8UC1 || region.type() != CV_8UC1 || known.size() != image.size() || region.size() != image.size())
    throw std::invalid_argument("fillFromNeighbours: the masks must be 8-bit and the image's size");
  const int n = image.channels();
  // Most captures have few holes or none: found with vectorised mask operations first.
  const cv::Mat holeMask = region & ~known;
  if (cv::countNonZero(holeMask) == 0 || cv::countNonZero(known) == 0) return 0;
  std::vector<cv::Point> holes;
  cv::findNonZero(holeMask, holes);
  // Push: the pyramid of known pixels, down to one texel.
  std::vector<Level> pyramid(1);
  pyramid[0].sum = cv::Mat(image.size(), image.type(), cv::Scalar::all(0));
  pyramid[0].weight = cv::Mat(image.size(), CV_32FC1, cv::Scalar(0));
  image.copyTo(pyramid[0].sum, known);
  pyramid[0].weight.setTo(1.0f, known);
  while (pyramid.back().sum.cols > 1 || pyramid.back().sum.rows > 1) pyramid.push_back(halve(pyramid.back()));
  // Pull: each hole from the finest level whose neighbourhood of it holds a known pixel.
  for (const cv::Point& p : holes) {
    float* out = image.ptr<float>(p.y) + p.x * n;
    for (std::size_t l = 1; l < pyramid.size(); ++l) {
      const double scale = 1.0 / double(1 << l);
      const double fx = (p.x + 0.5) * scale - 0.5, fy = (p.y + 0.5) * scale - 0.5;
      const Level& level = pyramid[l];
      const int cx = std::clamp(int(std::floor(fx)), 0, level.sum.cols - 1), cy = std::clamp(int(std::floor(fy)), 0, level.sum.rows - 1);
      bool covered = false;
      for (int dy = 0; dy <= 1 && !covered; ++dy)
        for (int dx = 0; dx <= 1 && !covered; ++dx)
          covered = level.weight.at<float>(std::min(cy + dy, level.sum.rows - 1), std::min(cx + dx, level.sum.cols - 1)) > 0.0f;
      if (!covered && l + 1 < pyramid.size()) continue;
      sampleMean(level, fx, fy, n, out);
      break;
    }
  }
  // Laplace smoothing of the holes (Gauss-Seidel), the known pixels fixed.
  for (int it = 0; it < smoothingIterations; ++it)
    for (const cv::Point& p : holes) {
      double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      int count = 0;
      const cv::Point nb[4] = {{p.x - 1, p.y}, {p.x + 1, p.y}, {p.x, p.y - 1}, {p.x, p.y + 1}};
      for (const cv::Point& q : nb) {
        if (q.x < 0 || q.y < 0 || q.x >= image.cols || q.y >= image.rows) continue;
        if (!known.at<uchar>(q.y, q.x) && !region.at<uchar>(q.y, q.x)) continue;  // outside: no information
        const float* v = image.ptr<float>(q.y) + q.x * n;
        for (int c = 0; c < n; ++c) acc[c] += v[c];
        ++count;
      }
      if (!count) continue;
      float* out = image.ptr<float>(p.y) + p.x * n;
      for (int c = 0; c < n; ++c) out[c] = float(acc[c] / count);
    }
  return static_cast<int>(holes.size());
}

int inpaintNormals(cv::Mat& normals, const cv::Mat& known, const cv::Mat& region) {
  if (normals.type() != CV_32FC3) throw std::invalid_argument("inpaintNormals: normals must be float32 xyz");
  const int filled = fillFromNeighbours(normals, known, region);
  if (!filled) return 0;
  for (int y = 0; y < normals.rows; ++y) {
    cv::Vec3f* n = normals.ptr<cv::Vec3f>(y);
    for (int x = 0; x < normals.cols; ++x) {
      if (known.at<uchar>(y, x) || !region.at<uchar>(y, x)) continue;
      const float len = std::sqrt(n[x].dot(n[x]));
      n[x] = len > 1e-6f ? n[x] / len : cv::Vec3f(0, 0, 1);
    }
  }
  return filled;
}

cv::Mat fitConfidence(const cv::Mat& residual, const cv::Mat& albedo, const cv::Mat& solved, const cv::Mat& samplesUsed) {
  if (!samplesUsed.empty() && (samplesUsed.type() != CV_8UC1 || samplesUsed.size() != residual.size()))
    throw std::invalid_argument("fitConfidence: the sample counts must be 8-bit and the residual's size");
  cv::Mat c(residual.size(), CV_32FC1, cv::Scalar(0));
  const int channels = albedo.channels();
  skg::parallelFor(cv::Range(0, c.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const uchar* s = solved.ptr<uchar>(y);
      const float* res = residual.ptr<float>(y);
      const float* a = albedo.ptr<float>(y);
      float* out = c.ptr<float>(y);
      for (int x = 0; x < c.cols; ++x) {
        if (!s[x]) continue;
        float mean = 0.0f;
        for (int k = 0; k < channels; ++k) mean += a[x * channels + k];
        mean /= float(channels);
        const float scale = std::max(kConfidenceResidual * mean, 1e-12f);
        float r = res[x] / scale;
        if (!samplesUsed.empty()) {
          const int k = samplesUsed.ptr<uchar>(y)[x];
          r = k > 3 ? r * std::sqrt(float(k) / float(k - 3)) : 1.0f;
        }
        out[x] = 1.0f / (1.0f + r * r);
      }
    }
  });
  return c;
}

int regularizeUnreliable(cv::Mat& normals, const cv::Mat& confidence, const cv::Mat& region, int iterations) {
  if (normals.type() != CV_32FC3) throw std::invalid_argument("regularizeUnreliable: normals must be float32 xyz");
  if (confidence.type() != CV_32FC1 || region.type() != CV_8UC1 || confidence.size() != normals.size() || region.size() != normals.size())
    throw std::invalid_argument("regularizeUnreliable: the confidence must be float, the region 8-bit, both the normals' size");
  // The unreliable pixels, by colour of a checkerboard: a pixel's 4 neighbours
  // have the other colour, so each colour's pixels update independently (in parallel).
  struct Pixel {
    int x, y;
    float weight;
    cv::Vec3f fit;
  };
  std::vector<Pixel> colour[2];
  for (int y = 0; y < normals.rows; ++y) {
    const uchar* in = region.ptr<uchar>(y);
    const float* c = confidence.ptr<float>(y);
    const cv::Vec3f* n = normals.ptr<cv::Vec3f>(y);
    for (int x = 0; x < normals.cols; ++x) {
      if (!in[x] || !(c[x] < kReliableConfidence)) continue;
      const float w = std::max(0.0f, c[x]) / (kReliableConfidence - std::max(0.0f, c[x]));
      colour[(x + y) & 1].push_back({x, y, w * w, n[x]});
    }
  }
  const int count = static_cast<int>(colour[0].size() + colour[1].size());
  if (!count) return 0;
  for (int it = 0; it < iterations; ++it)
    for (const auto& pixels : colour)
      skg::parallelFor(cv::Range(0, static_cast<int>(pixels.size())), [&](const cv::Range& r) {
        for (int k = r.start; k < r.end; ++k) {
          const Pixel& p = pixels[k];
          cv::Vec3f acc = p.weight * p.fit;
          const cv::Point nb[4] = {{p.x - 1, p.y}, {p.x + 1, p.y}, {p.x, p.y - 1}, {p.x, p.y + 1}};
          for (const cv::Point& q : nb)
            if (q.x >= 0 && q.y >= 0 && q.x < normals.cols && q.y < normals.rows && region.at<uchar>(q.y, q.x)) acc += normals.at<cv::Vec3f>(q.y, q.x);
          const float len = std::sqrt(acc.dot(acc));
          if (len > 1e-6f) normals.at<cv::Vec3f>(p.y, p.x) = acc / len;
        }
      });
  return count;
}

}  // namespace skg
