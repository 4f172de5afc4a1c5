#include "MultiresolutionSpline.h"

#include <algorithm>
#include <climits>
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

// Where a coarse level holds anything: the bounding box of its non-zero
// texels (of either matrix), empty when there are none.
cv::Rect nonZeroBox(const cv::Mat& mask, const cv::Mat& vectors) {
  int x0 = INT_MAX, y0 = INT_MAX, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.rows; ++y) {
    const float* m = mask.ptr<float>(y);
    const float* v = vectors.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (m[x] != 0.0f || v[3 * x] != 0.0f || v[3 * x + 1] != 0.0f || v[3 * x + 2] != 0.0f) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  }
  return x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

// cv::pyrUp(coarse, fine size) inside `roi` only (even x and y): the coarse
// texels it needs with two of margin, expanded, the margin cut off. Inside
// the margin the expansion reads the same coarse texels as the whole
// image's does, and at the image's edges it meets the same edges, so the
// texels are the same.
cv::Mat expandInside(const cv::Mat& coarse, cv::Size fine, cv::Rect roi) {
  const int cx0 = std::max(0, roi.x / 2 - 2), cy0 = std::max(0, roi.y / 2 - 2);
  const int cx1 = std::min(coarse.cols, (roi.x + roi.width + 1) / 2 + 2), cy1 = std::min(coarse.rows, (roi.y + roi.height + 1) / 2 + 2);
  const cv::Size dst(cx1 == coarse.cols ? fine.width - 2 * cx0 : 2 * (cx1 - cx0), cy1 == coarse.rows ? fine.height - 2 * cy0 : 2 * (cy1 - cy0));
  cv::Mat up;
  cv::pyrUp(coarse(cv::Rect(cx0, cy0, cx1 - cx0, cy1 - cy0)), up, dst);
  return up(cv::Rect(roi.x - 2 * cx0, roi.y - 2 * cy0, roi.width, roi.height));
}

}  // namespace

SplineWeights splineWeights(const cv::Mat& labels, int levels) {
  SplineWeights w;
  w.levels = levels;
  w.weight.resize(static_cast<std::size_t>(levels));
  if (levels < 2) return w;
  cv::Mat used(labels.size(), CV_32FC1);
  forRows(labels.rows, [&](int y) {
    const int* l = labels.ptr<int>(y);
    float* u = used.ptr<float>(y);
    for (int x = 0; x < labels.cols; ++x) u[x] = l[x] >= 0 ? 1.0f : 0.0f;
  });
  cv::pyrDown(used, w.weight[1]);
  for (int l = 2; l < levels; ++l) cv::pyrDown(w.weight[static_cast<std::size_t>(l - 1)], w.weight[static_cast<std::size_t>(l)]);
  return w;
}

namespace {

// Region k's share, produced one band of up to kSplineTile rows at a time
// (bands follow the tile rows, so a band is a row of tiles): fn(band, values)
// with values the share inside `band` (CV_32FC3 of band's size). Bands
// outside the share's reach, where it is zero, are not produced.
template <class BandFn>
void forShareBands(const cv::Mat& image, const cv::Mat& labels, int k, const SplineWeights& weights, BandFn fn) {
  const cv::Size size = labels.size();
  const int levels = weights.levels;
  if (levels <= 1) {
    for (int y0 = 0; y0 < size.height; y0 += kSplineTile) {
      const cv::Rect band(0, y0, size.width, std::min(kSplineTile, size.height - y0));
      cv::Mat values(band.size(), CV_32FC3);
      forRows(band.height, [&](int y) {
        const int* l = labels.ptr<int>(band.y + y);
        const cv::Vec3f* im = image.ptr<cv::Vec3f>(band.y + y);
        cv::Vec3f* o = values.ptr<cv::Vec3f>(y);
        for (int x = 0; x < size.width; ++x) o[x] = l[x] == k ? im[x] : cv::Vec3f(0, 0, 0);
      });
      fn(band, values);
    }
    return;
  }
  std::vector<cv::Mat> g(static_cast<std::size_t>(levels)), m(static_cast<std::size_t>(levels));
  {
    cv::Mat mask0;
    regionMaskFloat(labels, k, mask0);
    cv::pyrDown(image, g[1]);
    cv::pyrDown(mask0, m[1]);
  }
  for (int l = 2; l < levels; ++l) {
    cv::pyrDown(g[l - 1], g[l]);
    cv::pyrDown(m[l - 1], m[l]);
  }
  // Levels 1..: m (g - expand(g of the next level)) / max(W, 1e-6), zero
  // where the mask is; collapsed from the coarsest level down to level 1.
  cv::Mat collapsed;
  for (int l = levels - 1; l >= 1; --l) {
    const bool top = l + 1 == levels;
    cv::Mat expanded, expandedCoarser;
    if (!top) {
      cv::pyrUp(g[l + 1], expanded, g[l].size());
      cv::pyrUp(collapsed, expandedCoarser, g[l].size());
    }
    cv::Mat level(g[l].size(), CV_32FC3);
    const cv::Mat& w = weights.weight[static_cast<std::size_t>(l)];
    forRows(level.rows, [&](int y) {
      const cv::Vec3f* gr = g[l].ptr<cv::Vec3f>(y);
      const cv::Vec3f* er = top ? nullptr : expanded.ptr<cv::Vec3f>(y);
      const cv::Vec3f* cr = top ? nullptr : expandedCoarser.ptr<cv::Vec3f>(y);
      const float* mr = m[l].ptr<float>(y);
      const float* wr = w.ptr<float>(y);
      cv::Vec3f* o = level.ptr<cv::Vec3f>(y);
      for (int x = 0; x < level.cols; ++x) {
        cv::Vec3f b(0, 0, 0);
        if (mr[x] != 0.0f) {
          const float d = std::max(wr[x], 1e-6f);
          for (int c = 0; c < 3; ++c) b[c] = (er ? gr[x][c] - er[x][c] : gr[x][c]) * mr[x] / d;
        }
        o[x] = cr ? cv::Vec3f(cr[x][0] + b[0], cr[x][1] + b[1], cr[x][2] + b[2]) : b;
      }
    });
    collapsed = level;
  }
  // Level 0, inside the share's reach only (twice level 1's non-zero box,
  // grown by the expansion's support, on even texels), band by band: the
  // collapsed coarse share expanded; region k's texels add their Laplacian,
  // image - expand(level 1).
  const cv::Rect box = nonZeroBox(m[1], collapsed);
  if (box.empty()) return;
  const int x0 = std::max(0, 2 * box.x - 4), y0 = std::max(0, 2 * box.y - 4);
  const cv::Rect reach(x0, y0, std::min(size.width, 2 * (box.x + box.width) + 4) - x0, std::min(size.height, 2 * (box.y + box.height) + 4) - y0);
  for (int row = reach.y / kSplineTile * kSplineTile; row < reach.y + reach.height; row += kSplineTile) {
    const int top = std::max(row, reach.y), bottom = std::min(row + kSplineTile, reach.y + reach.height);
    const cv::Rect band(reach.x, top, reach.width, bottom - top);
    const cv::Mat up1 = expandInside(g[1], size, band), upCollapsed = expandInside(collapsed, size, band);
    cv::Mat values(band.size(), CV_32FC3);
    forRows(band.height, [&](int y) {
      const int* l = labels.ptr<int>(band.y + y) + band.x;
      const cv::Vec3f* im = image.ptr<cv::Vec3f>(band.y + y) + band.x;
      const cv::Vec3f* u1 = up1.ptr<cv::Vec3f>(y);
      const cv::Vec3f* uc = upCollapsed.ptr<cv::Vec3f>(y);
      cv::Vec3f* o = values.ptr<cv::Vec3f>(y);
      for (int x = 0; x < band.width; ++x) {
        o[x] = uc[x];
        if (l[x] == k)
          for (int c = 0; c < 3; ++c) o[x][c] += im[x][c] - u1[x][c];
      }
    });
    fn(band, values);
  }
}

}  // namespace

SplineShare splineShare(const cv::Mat& image, const cv::Mat& labels, int k, const SplineWeights& weights) {
  SplineShare out;
  out.size = labels.size();
  const TileGrid grid = splineTileGrid(out.size);
  out.tile.resize(static_cast<std::size_t>(grid.count()));
  forShareBands(image, labels, k, weights, [&](const cv::Rect& band, const cv::Mat& values) {
    const int row = band.y / kSplineTile;
    skg::parallelFor(cv::Range(band.x / kSplineTile, (band.x + band.width - 1) / kSplineTile + 1), [&](const cv::Range& r) {
      for (int col = r.start; col < r.end; ++col) {
        const int t = static_cast<int>(grid.index(col, row));
        const cv::Rect tileRect = grid.rect(t), part = tileRect & band;
        bool any = false;
        for (int y = 0; y < part.height && !any; ++y) {
          const float* p = values.ptr<float>(part.y - band.y + y) + 3 * (part.x - band.x);
          for (int i = 0; i < 3 * part.width; ++i)
            if (p[i] != 0.0f) {
              any = true;
              break;
            }
        }
        if (!any) continue;
        cv::Mat& block = out.tile[static_cast<std::size_t>(t)];
        block = cv::Mat(kSplineTile, kSplineTile, CV_32FC3, cv::Scalar::all(0));
        values(part - band.tl()).copyTo(block(cv::Rect(part.x - tileRect.x, part.y - tileRect.y, part.width, part.height)));
      }
    });
  });
  return out;
}

void sumSharesIntoTile(const std::vector<const SplineShare*>& shares, int tile, cv::Mat& out) {
  const cv::Rect rect = splineTileGrid(out.size()).rect(tile);
  for (int y = 0; y < rect.height; ++y) {
    cv::Vec3f* o = out.ptr<cv::Vec3f>(rect.y + y) + rect.x;
    for (int x = 0; x < rect.width; ++x) o[x] = cv::Vec3f(0, 0, 0);
    for (const SplineShare* s : shares) {
      if (!s->has(tile)) continue;
      const cv::Vec3f* p = s->row(tile, y);
      for (int x = 0; x < rect.width; ++x) o[x] = cv::Vec3f(o[x][0] + p[x][0], o[x][1] + p[x][1], o[x][2] + p[x][2]);
    }
    for (int x = 0; x < rect.width; ++x) o[x] = unitNormal(o[x]);
  }
}

cv::Mat multiresolutionSpline(const std::vector<cv::Mat>& images, const cv::Mat& labels, int levels) {
  if (images.empty()) throw std::invalid_argument("at least one image is needed");
  const cv::Size size = labels.size();
  if (labels.type() != CV_32SC1) throw std::invalid_argument("labels must be CV_32SC1");
  for (const cv::Mat& im : images)
    if (im.size() != size || im.type() != CV_32FC3) throw std::invalid_argument("images must be CV_32FC3 of the labels' size");
  if (levels <= 0) levels = splineLevels(size);
  const SplineWeights weights = splineWeights(labels, levels);
  // Each share added as it is made, in region order: the sums the tiles
  // of kept shares give (sumSharesIntoTile), without keeping the shares.
  cv::Mat out(size, CV_32FC3, cv::Scalar::all(0));
  for (int k = 0; k < static_cast<int>(images.size()); ++k)
    forShareBands(images[static_cast<std::size_t>(k)], labels, k, weights, [&](const cv::Rect& band, const cv::Mat& values) {
      forRows(band.height, [&](int y) {
        cv::Vec3f* o = out.ptr<cv::Vec3f>(band.y + y) + band.x;
        const cv::Vec3f* v = values.ptr<cv::Vec3f>(y);
        for (int x = 0; x < band.width; ++x) o[x] = cv::Vec3f(o[x][0] + v[x][0], o[x][1] + v[x][1], o[x][2] + v[x][2]);
      });
    });
  renormalize(out);
  return out;
}

}  // namespace skg
