#include "TextureMetrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>

#include <opencv2/flann.hpp>
#include <opencv2/imgproc.hpp>

namespace skg {
namespace {

void requireNormals(const cv::Mat& m, const char* what) {
  if (m.empty() || m.type() != CV_32FC3) throw std::invalid_argument(std::string(what) + " must be a float32 xyz normal map");
}

cv::Mat histogram(const cv::Mat& channel) {
  cv::Mat hist(1, 32, CV_64F, cv::Scalar(0));
  for (int y = 0; y < channel.rows; ++y) {
    const float* p = channel.ptr<float>(y);
    for (int x = 0; x < channel.cols; ++x) {
      const int bin = std::clamp(static_cast<int>((p[x] + 1.0f) * 16.0f), 0, 31);
      hist.at<double>(bin) += 1.0;
    }
  }
  return hist / double(channel.total());
}

// Welch estimate of the radially averaged power spectrum of one channel.
std::vector<double> radialSpectrum(const cv::Mat& channel, int tile) {
  tile = std::min({tile, channel.rows, channel.cols});
  cv::Mat window;
  cv::createHanningWindow(window, cv::Size(tile, tile), CV_32F);
  const int bins = tile / 2;
  std::vector<double> power(bins, 0.0), count(bins, 0.0);
  const int step = std::max(1, tile / 2);
  int tiles = 0;
  for (int y = 0; y + tile <= channel.rows; y += step)
    for (int x = 0; x + tile <= channel.cols; x += step) {
      cv::Mat t = channel(cv::Rect(x, y, tile, tile)).clone();
      t -= cv::mean(t)[0];
      t = t.mul(window);
      cv::Mat spec;
      cv::dft(t, spec, cv::DFT_COMPLEX_OUTPUT);
      for (int v = 0; v < tile; ++v)
        for (int u = 0; u < tile; ++u) {
          const int fu = u <= tile / 2 ? u : u - tile, fv = v <= tile / 2 ? v : v - tile;
          const int r = static_cast<int>(std::lround(std::sqrt(double(fu * fu + fv * fv))));
          if (r < 1 || r > bins) continue;
          const cv::Vec2f c = spec.at<cv::Vec2f>(v, u);
          power[r - 1] += double(c[0]) * c[0] + double(c[1]) * c[1];
          count[r - 1] += 1.0;
        }
      ++tiles;
    }
  for (int i = 0; i < bins; ++i) power[i] = count[i] > 0 ? power[i] / count[i] : 0.0;
  return power;
}

cv::Mat channelOf(const cv::Mat& m, int c) {
  cv::Mat out;
  cv::extractChannel(m, out, c);
  return out;
}

// Rows of `patch`x`patch`x3 neighbourhoods at the given top-left corners.
cv::Mat patchRows(const cv::Mat& img, const std::vector<cv::Point>& corners, int patch) {
  cv::Mat rows(static_cast<int>(corners.size()), patch * patch * 3, CV_32F);
  for (int i = 0; i < rows.rows; ++i) {
    float* r = rows.ptr<float>(i);
    for (int dy = 0; dy < patch; ++dy) {
      const float* src = img.ptr<float>(corners[i].y + dy) + 3 * corners[i].x;
      std::copy(src, src + 3 * patch, r + dy * patch * 3);
    }
  }
  return rows;
}

}  // namespace

double histogramL1(const cv::Mat& a, const cv::Mat& b) {
  requireNormals(a, "the first map");
  requireNormals(b, "the second map");
  double sum = 0;
  for (int c = 0; c < 3; ++c) sum += cv::norm(histogram(channelOf(a, c)), histogram(channelOf(b, c)), cv::NORM_L1);
  return sum / 3.0;
}

double powerSpectrumDistance(const cv::Mat& a, const cv::Mat& b, int tile) {
  requireNormals(a, "the first map");
  requireNormals(b, "the second map");
  tile = std::min({tile, a.rows, a.cols, b.rows, b.cols});
  double sum = 0;
  int n = 0;
  for (int c = 0; c < 2; ++c) {
    const auto pa = radialSpectrum(channelOf(a, c), tile), pb = radialSpectrum(channelOf(b, c), tile);
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const double d = std::log10((pa[i] + 1e-12) / (pb[i] + 1e-12));
      sum += d * d;
      ++n;
    }
  }
  return n ? std::sqrt(sum / n) : 0.0;
}

double poreDensity(const cv::Mat& normals, double zThreshold, int minArea) {
  requireNormals(normals, "the normal map");
  cv::Mat steep = channelOf(normals, 2) < zThreshold;
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(steep, labels, stats, centroids, 8, CV_32S);
  int blobs = 0;
  for (int i = 1; i < count; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= minArea) ++blobs;
  return 1000.0 * blobs / double(normals.total());
}

double exemplarCoverage(const cv::Mat& exemplar, const cv::Mat& output, int patch, int cell, int stride) {
  requireNormals(exemplar, "the exemplar");
  requireNormals(output, "the output");
  std::vector<cv::Point> src, dst;
  for (int y = 0; y + patch <= exemplar.rows; ++y)
    for (int x = 0; x + patch <= exemplar.cols; ++x) src.emplace_back(x, y);
  for (int y = 0; y + patch <= output.rows; y += stride)
    for (int x = 0; x + patch <= output.cols; x += stride) dst.emplace_back(x, y);
  if (src.empty() || dst.empty()) return 0.0;
  const cv::Mat srcRows = patchRows(exemplar, src, patch), dstRows = patchRows(output, dst, patch);
  const cv::PCA pca(srcRows, cv::Mat(), cv::PCA::DATA_AS_ROW, std::min(16, srcRows.cols));
  cv::Mat srcP = pca.project(srcRows), dstP = pca.project(dstRows);
  // The randomised forest draws its split dimensions from OpenCV's
  // per-thread RNG: seeded for the build (and restored), so that the share
  // is one number for one pair of maps, whatever ran on the thread before.
  const std::uint64_t callersState = cv::theRNG().state;
  cv::theRNG().state = 0x5eedc0ffeeULL;
  cv::flann::Index index(srcP, cv::flann::KDTreeIndexParams(4));
  cv::theRNG().state = callersState;
  cv::Mat idx, dist;
  index.knnSearch(dstP, idx, dist, 1, cv::flann::SearchParams(64));
  // The patch's centre pixel decides which exemplar cell it came from.
  const int cellsX = (exemplar.cols + cell - 1) / cell, cellsY = (exemplar.rows + cell - 1) / cell;
  std::vector<unsigned char> hit(static_cast<std::size_t>(cellsX) * cellsY, 0);
  for (int i = 0; i < idx.rows; ++i) {
    const cv::Point p = src[idx.at<int>(i, 0)] + cv::Point(patch / 2, patch / 2);
    hit[static_cast<std::size_t>(p.y / cell) * cellsX + p.x / cell] = 1;
  }
  // Cells whose centre no patch centre can reach (the border half-patch) are not counted.
  int reachable = 0, covered = 0;
  for (int cy = 0; cy < cellsY; ++cy)
    for (int cx = 0; cx < cellsX; ++cx) {
      const int x0 = cx * cell, y0 = cy * cell;
      const bool canHit = x0 + cell > patch / 2 && x0 <= exemplar.cols - 1 - patch / 2 && y0 + cell > patch / 2 &&
                          y0 <= exemplar.rows - 1 - patch / 2;
      if (!canHit) continue;
      ++reachable;
      covered += hit[static_cast<std::size_t>(cy) * cellsX + cx];
    }
  return reachable ? double(covered) / reachable : 0.0;
}

double repetition(const cv::Mat& output, int minLag) {
  requireNormals(output, "the output");
  const int w = output.cols, h = output.rows;
  const int pw = cv::getOptimalDFTSize(2 * w), ph = cv::getOptimalDFTSize(2 * h);
  double total = 0;
  for (int c = 0; c < 2; ++c) {
    cv::Mat ch = channelOf(output, c);
    ch -= cv::mean(ch)[0];
    cv::Mat padded(ph, pw, CV_32F, cv::Scalar(0));
    ch.copyTo(padded(cv::Rect(0, 0, w, h)));
    cv::Mat spec, power, corr;
    cv::dft(padded, spec, cv::DFT_COMPLEX_OUTPUT);
    cv::mulSpectrums(spec, spec, power, 0, true);
    cv::dft(power, corr, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
    const double r0 = corr.at<float>(0, 0) / double(w * h);
    if (!(r0 > 0)) continue;
    double best = 0;
    for (int dy = -h / 2; dy <= h / 2; ++dy)
      for (int dx = -w / 2; dx <= w / 2; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) < minLag) continue;
        const double overlap = double(w - std::abs(dx)) * (h - std::abs(dy));
        const float v = corr.at<float>((dy + ph) % ph, (dx + pw) % pw);
        best = std::max(best, v / overlap / r0);
      }
    total += best;
  }
  return total / 2.0;
}

TextureReport measureTexture(const cv::Mat& exemplar, const cv::Mat& output) {
  TextureReport r;
  r.histL1 = histogramL1(exemplar, output);
  r.psd = powerSpectrumDistance(exemplar, output);
  r.poreDensityExemplar = poreDensity(exemplar);
  r.poreDensityOutput = poreDensity(output);
  r.coverage = exemplarCoverage(exemplar, output);
  r.repetition = repetition(output);
  return r;
}

}  // namespace skg
