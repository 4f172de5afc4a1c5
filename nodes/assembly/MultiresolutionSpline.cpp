#include "MultiresolutionSpline.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "common/NormalMaps.h"
#include "nodes/common/Parallel.h"

namespace skg {

int splineLevels(cv::Size size) {
  int levels = 1;
  while (levels < 7 && (std::min(size.width, size.height) >> levels) >= 16) ++levels;
  return levels;
}

namespace {

template <class RowFn>
void forRows(int rows, RowFn fn) {
  skg::parallelFor(cv::Range(0, rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) fn(y);
  });
}

// Region k's mask at level 0, 1.0 or 0.0 (exactly what a 0/255 mask
// converted with scale 1/255 gives).
void regionMaskFloat(const cv::Mat& labels, int k, cv::Mat& mask) {
  mask.create(labels.size(), CV_32FC1);
  forRows(labels.rows, [&](int y) {
    const int* l = labels.ptr<int>(y);
    float* m = mask.ptr<float>(y);
    for (int x = 0; x < labels.cols; ++x) m[x] = l[x] == k ? 1.0f : 0.0f;
  });
}

// blended += (g - up) * m and weight += m where m != 0 (first region: =).
// Where m is 0 the product is 0 and adding it changes nothing, so skipping
// it keeps the result while only touching the region's neighbourhood.
void accumulateLevel(const cv::Mat& g, const cv::Mat* up, const cv::Mat& m, bool first, cv::Mat& blended, cv::Mat& weight) {
  if (first) {
    blended.create(g.size(), CV_32FC3);
    weight.create(g.size(), CV_32FC1);
  }
  forRows(g.rows, [&](int y) {
    const cv::Vec3f* gr = g.ptr<cv::Vec3f>(y);
    const cv::Vec3f* ur = up ? up->ptr<cv::Vec3f>(y) : nullptr;
    const float* mr = m.ptr<float>(y);
    cv::Vec3f* br = blended.ptr<cv::Vec3f>(y);
    float* wr = weight.ptr<float>(y);
    for (int x = 0; x < g.cols; ++x) {
      const float mk = mr[x];
      if (first) {
        const cv::Vec3f lap = ur ? cv::Vec3f(gr[x][0] - ur[x][0], gr[x][1] - ur[x][1], gr[x][2] - ur[x][2]) : gr[x];
        br[x] = cv::Vec3f(lap[0] * mk, lap[1] * mk, lap[2] * mk);
        wr[x] = mk;
      } else if (mk != 0.0f) {
        const cv::Vec3f lap = ur ? cv::Vec3f(gr[x][0] - ur[x][0], gr[x][1] - ur[x][1], gr[x][2] - ur[x][2]) : gr[x];
        br[x][0] += lap[0] * mk;
        br[x][1] += lap[1] * mk;
        br[x][2] += lap[2] * mk;
        wr[x] += mk;
      }
    }
  });
}

}  // namespace

cv::Mat multiresolutionSpline(const std::vector<cv::Mat>& images, const cv::Mat& labels, int levels) {
  if (images.empty()) throw std::invalid_argument("at least one image is needed");
  const cv::Size size = labels.size();
  if (labels.type() != CV_32SC1) throw std::invalid_argument("labels must be CV_32SC1");
  for (const cv::Mat& im : images)
    if (im.size() != size || im.type() != CV_32FC3) throw std::invalid_argument("images must be CV_32FC3 of the labels' size");
  if (levels <= 0) levels = splineLevels(size);
  const int K = static_cast<int>(images.size());

  // Levels 1.. accumulate the blend; level 0 is written straight into `out`.
  std::vector<cv::Mat> blended(levels), weight(levels);
  std::vector<cv::Mat> g(levels), m(levels), up(levels);
  cv::Mat out(size, CV_32FC3, cv::Scalar::all(0)), mask0;
  for (int k = 0; k < K; ++k) {
    const cv::Mat& image = images[k];
    if (levels > 1) {
      regionMaskFloat(labels, k, mask0);
      cv::pyrDown(image, g[1]);
      cv::pyrDown(mask0, m[1]);
      for (int l = 2; l < levels; ++l) {
        cv::pyrDown(g[l - 1], g[l]);
        cv::pyrDown(m[l - 1], m[l]);
      }
      cv::pyrUp(g[1], up[0], size);
    }
    // Level 0: region k's texels take its Laplacian, image - expand(level 1).
    const cv::Mat* expanded = levels > 1 ? &up[0] : nullptr;
    forRows(size.height, [&](int y) {
      const int* l = labels.ptr<int>(y);
      const cv::Vec3f* im = image.ptr<cv::Vec3f>(y);
      const cv::Vec3f* ur = expanded ? expanded->ptr<cv::Vec3f>(y) : nullptr;
      cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x)
        if (l[x] == k) o[x] = ur ? cv::Vec3f(im[x][0] - ur[x][0], im[x][1] - ur[x][1], im[x][2] - ur[x][2]) : im[x];
    });
    for (int l = 1; l < levels; ++l) {
      const bool top = l + 1 == levels;
      if (!top) cv::pyrUp(g[l + 1], up[l], g[l].size());
      accumulateLevel(g[l], top ? nullptr : &up[l], m[l], k == 0, blended[l], weight[l]);
    }
  }
  // Normalise by the mask weights (they sum to 1 inside the used texels).
  for (int l = 1; l < levels; ++l)
    forRows(blended[l].rows, [&, l](int y) {
      cv::Vec3f* b = blended[l].ptr<cv::Vec3f>(y);
      const float* w = weight[l].ptr<float>(y);
      for (int x = 0; x < blended[l].cols; ++x) {
        const float d = std::max(w[x], 1e-6f);
        b[x] = cv::Vec3f(b[x][0] / d, b[x][1] / d, b[x][2] / d);
      }
    });
  // Collapse: expand and add, coarsest first.
  if (levels > 1) {
    cv::Mat acc = blended[levels - 1];
    for (int l = levels - 2; l >= 1; --l) {
      cv::pyrUp(acc, up[l], blended[l].size());
      cv::add(up[l], blended[l], blended[l]);
      acc = blended[l];
    }
    cv::pyrUp(acc, up[0], size);
    forRows(size.height, [&](int y) {
      const cv::Vec3f* u = up[0].ptr<cv::Vec3f>(y);
      cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x) o[x] = cv::Vec3f(u[x][0] + o[x][0], u[x][1] + o[x][1], u[x][2] + o[x][2]);
    });
  }
  renormalize(out);
  return out;
}

}  // namespace skg
