#include "WeiLevoy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "nodes/common/Parallel.h"

namespace skg {
namespace {

struct Offsets {
  std::vector<cv::Point> current;  // causal half of the N x N window
  std::vector<cv::Point> coarse;   // full 3 x 3 on the coarser level
};

Offsets makeOffsets(int n, bool withCoarse) {
  Offsets o;
  const int r = n / 2;
  for (int dy = -r; dy <= 0; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dy < 0 || dx < 0) o.current.emplace_back(dx, dy);
  if (withCoarse)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) o.coarse.emplace_back(dx, dy);
  return o;
}

inline int wrapOrClamp(int v, int n, bool wrap) {
  if (wrap) return (v % n + n) % n;
  return std::clamp(v, 0, n - 1);
}

// The neighbourhood vector of (x, y): current-level causal samples, then the
// coarser level's 3 x 3 around (x/2, y/2).
void gather(const cv::Mat& cur, const cv::Mat* coarse, int x, int y, const Offsets& off, bool wrap, float* v) {
  for (const cv::Point& d : off.current) {
    const cv::Vec3f p = cur.at<cv::Vec3f>(wrapOrClamp(y + d.y, cur.rows, wrap), wrapOrClamp(x + d.x, cur.cols, wrap));
    *v++ = p[0];
    *v++ = p[1];
    *v++ = p[2];
  }
  if (!coarse) return;
  for (const cv::Point& d : off.coarse) {
    const cv::Vec3f p = coarse->at<cv::Vec3f>(wrapOrClamp(y / 2 + d.y, coarse->rows, wrap), wrapOrClamp(x / 2 + d.x, coarse->cols, wrap));
    *v++ = p[0];
    *v++ = p[1];
    *v++ = p[2];
  }
}

float distance2(const float* a, const float* b, int d) {
  float s = 0;
  for (int i = 0; i < d; ++i) {
    const float t = a[i] - b[i];
    s += t * t;
  }
  return s;
}

// Tree-structured vector quantiser over the rows of `data`.
class Tsvq {
public:
  Tsvq(const cv::Mat& data, std::uint64_t seed) : data_(data) {
    std::vector<int> all(data.rows);
    std::iota(all.begin(), all.end(), 0);
    build(all, 0, seed);
  }

  // Best-bin-first: descend to the nearest leaf, then revisit the most
  // promising branches not taken, up to `leaves` leaves searched exactly.
  int nearest(const float* q, int leaves) const {
    const int d = data_.cols;
    std::vector<std::pair<float, int>> pending;  // (distance to centroid, node), a small heap
    auto cmp = [](const std::pair<float, int>& a, const std::pair<float, int>& b) { return a.first > b.first; };
    pending.emplace_back(0.0f, 0);
    int best = -1, visited = 0;
    float bestD = std::numeric_limits<float>::max();
    while (!pending.empty() && visited < leaves) {
      std::pop_heap(pending.begin(), pending.end(), cmp);
      int node = pending.back().second;
      pending.pop_back();
      while (nodes_[node].left >= 0) {
        const Node& n = nodes_[node];
        const float dl = distance2(q, &centroids_[n.left * d], d), dr = distance2(q, &centroids_[n.right * d], d);
        const bool goLeft = dl <= dr;
        pending.emplace_back(goLeft ? dr : dl, goLeft ? n.right : n.left);
        std::push_heap(pending.begin(), pending.end(), cmp);
        node = goLeft ? n.left : n.right;
      }
      for (int i : nodes_[node].members) {
        const float dd = distance2(q, data_.ptr<float>(i), d);
        if (dd < bestD) {
          bestD = dd;
          best = i;
        }
      }
      ++visited;
    }
    return best;
  }

private:
  struct Node {
    int left = -1, right = -1;
    std::vector<int> members;  // leaves only
  };

  int build(std::vector<int>& idx, int depth, std::uint64_t seed) {
    const int d = data_.cols;
    const int me = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    centroids_.resize(centroids_.size() + d);
    std::vector<double> mean(d, 0.0);
    for (int i : idx)
      for (int k = 0; k < d; ++k) mean[k] += data_.at<float>(i, k);
    for (int k = 0; k < d; ++k) centroids_[me * d + k] = static_cast<float>(mean[k] / idx.size());
    if (idx.size() <= 8 || depth >= 24) {
      nodes_[me].members = idx;
      return me;
    }
    // 2-means started from the two sides of the principal axis (a few power
    // iterations): starting from extreme points instead splits off outliers
    // and leaves a deep, unbalanced tree.
    std::vector<float> axis(d, 0.0f);
    {
      const float* f = data_.ptr<float>(idx[(seed * 2654435761ull + depth) % idx.size()]);
      for (int k = 0; k < d; ++k) axis[k] = f[k] - centroids_[me * d + k] + 1e-3f * float((k * 7 + depth) % 5);
      std::vector<double> next(d);
      for (int it = 0; it < 4; ++it) {
        std::fill(next.begin(), next.end(), 0.0);
        for (int i : idx) {
          const float* v = data_.ptr<float>(i);
          double proj = 0;
          for (int k = 0; k < d; ++k) proj += (v[k] - centroids_[me * d + k]) * axis[k];
          for (int k = 0; k < d; ++k) next[k] += proj * (v[k] - centroids_[me * d + k]);
        }
        double norm = 0;
        for (double x : next) norm += x * x;
        norm = std::sqrt(norm);
        if (!(norm > 0)) break;
        for (int k = 0; k < d; ++k) axis[k] = static_cast<float>(next[k] / norm);
      }
    }
    std::vector<float> proj(idx.size());
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const float* v = data_.ptr<float>(idx[j]);
      float p = 0;
      for (int k = 0; k < d; ++k) p += (v[k] - centroids_[me * d + k]) * axis[k];
      proj[j] = p;
    }
    std::vector<float> sorted = proj;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float median = sorted[sorted.size() / 2];
    std::vector<float> ca(d, 0.0f), cb(d, 0.0f);
    {
      std::vector<double> sa(d, 0.0), sb(d, 0.0);
      std::size_t na = 0, nb = 0;
      for (std::size_t j = 0; j < idx.size(); ++j) {
        const float* v = data_.ptr<float>(idx[j]);
        auto& acc = proj[j] <= median ? sa : sb;
        (proj[j] <= median ? na : nb)++;
        for (int k = 0; k < d; ++k) acc[k] += v[k];
      }
      for (int k = 0; k < d; ++k) {
        ca[k] = na ? static_cast<float>(sa[k] / na) : 0.0f;
        cb[k] = nb ? static_cast<float>(sb[k] / nb) : 0.0f;
      }
    }
    std::vector<int> left, right;
    for (int it = 0; it < 3; ++it) {
      left.clear();
      right.clear();
      for (int i : idx) (distance2(data_.ptr<float>(i), ca.data(), d) <= distance2(data_.ptr<float>(i), cb.data(), d) ? left : right).push_back(i);
      if (left.empty() || right.empty()) break;
      for (auto* side : {&left, &right}) {
        std::vector<double> m(d, 0.0);
        for (int i : *side)
          for (int k = 0; k < d; ++k) m[k] += data_.at<float>(i, k);
        std::vector<float>& c = side == &left ? ca : cb;
        for (int k = 0; k < d; ++k) c[k] = static_cast<float>(m[k] / side->size());
      }
    }
    if (left.empty() || right.empty()) {
      nodes_[me].members = idx;
      return me;
    }
    std::vector<int>().swap(idx);
    const int l = build(left, depth + 1, seed);
    const int r = build(right, depth + 1, seed);
    nodes_[me].left = l;
    nodes_[me].right = r;
    return me;
  }

  const cv::Mat& data_;
  std::vector<Node> nodes_;
  std::vector<float> centroids_;
};

// Ashikhmin's coherent candidates for output pixel (x, y): the source of each
// already synthesised pixel of the causal window, shifted back by its offset
// (a continuation of that neighbour's patch), and the coarser level's source
// refined to this level; the best of them by neighbourhood distance.
struct CoherentMatch {
  int index = -1;  // row of C, or -1 when no neighbour has a source yet
  float distance = std::numeric_limits<float>::max();
};

CoherentMatch bestCoherent(const float* q, const cv::Mat& C, const cv::Mat& candIndex, const cv::Mat& src, const cv::Mat* coarseSrc, int x, int y,
                           const Offsets& off, bool wrap, std::vector<int>& seen) {
  seen.clear();
  const auto propose = [&](int sx, int sy) {
    if (sx < 0 || sy < 0 || sx >= candIndex.cols || sy >= candIndex.rows) return;
    const int idx = candIndex.at<int>(sy, sx);
    if (idx >= 0 && std::find(seen.begin(), seen.end(), idx) == seen.end()) seen.push_back(idx);
  };
  for (const cv::Point& d : off.current) {
    int nx = x + d.x, ny = y + d.y;
    if (wrap) {
      nx = wrapOrClamp(nx, src.cols, true);
      ny = wrapOrClamp(ny, src.rows, true);
    } else if (nx < 0 || ny < 0 || nx >= src.cols) {
      continue;
    }
    const cv::Vec2i sp = src.at<cv::Vec2i>(ny, nx);
    if (sp[0] >= 0) propose(sp[0] - d.x, sp[1] - d.y);
  }
  if (coarseSrc) {
    const cv::Vec2i sp = coarseSrc->at<cv::Vec2i>(std::min(y / 2, coarseSrc->rows - 1), std::min(x / 2, coarseSrc->cols - 1));
    if (sp[0] >= 0) propose(2 * sp[0] + (x & 1), 2 * sp[1] + (y & 1));
  }
  CoherentMatch m;
  for (int idx : seen) {
    const float dd = distance2(q, C.ptr<float>(idx), C.cols);
    if (dd < m.distance) {
      m.distance = dd;
      m.index = idx;
    }
  }
  return m;
}

// Leaves searched per query: one is the paper's TSVQ; a few more recover
// most of the exhaustive search's quality at a fraction of its cost.
constexpr int kTsvqLeaves = 6;

std::vector<cv::Mat> gaussianPyramid(const cv::Mat& img, int levels) {
  std::vector<cv::Mat> p{img};
  for (int l = 1; l < levels; ++l) {
    cv::Mat down;
    cv::pyrDown(p.back(), down);
    p.push_back(down);
  }
  return p;
}

int pyramidLevels(cv::Size exemplar, const WeiLevoyOptions& o) {
  if (o.levels > 0) return o.levels;
  int levels = 1;
  while (levels < 5 && (std::min(exemplar.width, exemplar.height) >> levels) >= 16 && (std::min(o.width, o.height) >> levels) >= 8) ++levels;
  return levels;
}

// Output pyramid sizes follow the requested size.
std::vector<cv::Size> outputPyramidSizes(const WeiLevoyOptions& o, int levels) {
  std::vector<cv::Size> sizes{cv::Size(o.width, o.height)};
  for (int l = 1; l < levels; ++l) sizes.push_back(cv::Size((sizes.back().width + 1) / 2, (sizes.back().height + 1) / 2));
  return sizes;
}

}  // namespace

WeiLevoyWork estimateWeiLevoyWork(cv::Size exemplar, const WeiLevoyOptions& o) {
  WeiLevoyWork w;
  w.levels = pyramidLevels(exemplar, o);
  const std::vector<cv::Size> sizes = outputPyramidSizes(o, w.levels);
  cv::Size ex = exemplar;
  double outputBytes = 0, candidateBytes = 0;
  for (int l = 0; l < w.levels; ++l) {
    const Offsets off = makeOffsets(o.neighborhood, l + 1 < w.levels);
    const double dims = 3.0 * double(off.current.size() + off.coarse.size());
    const double candidates = double(ex.area()), pixels = double(sizes[l].area());
    if (o.search == NeighborhoodSearch::Exhaustive) {
      w.distanceTerms += pixels * candidates * dims;
    } else {
      // Building: a few passes over the candidates per tree level; querying:
      // the leaves searched plus two centroids per level of the descent.
      const double depth = std::max(1.0, std::log2(std::max(1.0, candidates / 8.0)));
      w.distanceTerms += 12.0 * candidates * dims * depth + pixels * kTsvqLeaves * (8.0 + 2.0 * depth) * dims;
    }
    // Coherence: each neighbour's (and the coarser level's) source, evaluated exactly.
    if (o.coherence > 0) w.distanceTerms += pixels * double(off.current.size() + off.coarse.size() / 9) * dims;
    candidateBytes = std::max(candidateBytes, candidates * dims * 4.0 * (o.search == NeighborhoodSearch::Tsvq ? 1.5 : 1.0));
    outputBytes += pixels * 12.0;
    ex = cv::Size((ex.width + 1) / 2, (ex.height + 1) / 2);
  }
  w.bytes = candidateBytes + 2.0 * outputBytes + double(exemplar.area()) * 12.0 * 2.0;
  return w;
}

cv::Mat synthesizeWeiLevoy(const cv::Mat& exemplar, const cv::Mat& mask, const WeiLevoyOptions& o) {
  if (exemplar.type() != CV_32FC3) throw std::invalid_argument("the exemplar must be a float32 xyz normal map");
  if (o.neighborhood < 3 || o.neighborhood % 2 == 0) throw std::invalid_argument("the neighbourhood must be odd and at least 3");
  if (o.width < 1 || o.height < 1) throw std::invalid_argument("the output size must be positive");
  const int levels = pyramidLevels(exemplar.size(), o);
  const std::vector<cv::Mat> ex = gaussianPyramid(exemplar, levels);
  std::vector<cv::Mat> exMask;
  if (!mask.empty()) {
    exMask.push_back(mask > 0);
    for (int l = 1; l < levels; ++l) {
      cv::Mat m;
      cv::erode(exMask.back(), m, cv::Mat());
      cv::resize(m, m, ex[l].size(), 0, 0, cv::INTER_NEAREST);
      exMask.push_back(m);
    }
  }
  const std::vector<cv::Size> sizes = outputPyramidSizes(o, levels);
  cv::RNG rng(o.seed);
  std::vector<cv::Mat> out(levels), src(levels);
  double work = 0, done = 0;
  for (const auto& s : sizes) work += double(s.area());
  for (int l = levels - 1; l >= 0; --l) {
    const cv::Mat& E = ex[l];
    // Histogram-equalised noise: each pixel a random exemplar pixel of this level.
    out[l] = cv::Mat(sizes[l], CV_32FC3);
    for (int y = 0; y < out[l].rows; ++y)
      for (int x = 0; x < out[l].cols; ++x) out[l].at<cv::Vec3f>(y, x) = E.at<cv::Vec3f>(rng.uniform(0, E.rows), rng.uniform(0, E.cols));
    const bool hasCoarse = l + 1 < levels;
    const Offsets off = makeOffsets(o.neighborhood, hasCoarse);
    const int dims = 3 * static_cast<int>(off.current.size() + off.coarse.size());
    // Candidate neighbourhoods of the exemplar at this level.
    std::vector<cv::Point> cand;
    for (int y = 0; y < E.rows; ++y)
      for (int x = 0; x < E.cols; ++x)
        if (exMask.empty() || exMask[l].at<unsigned char>(y, x)) cand.emplace_back(x, y);
    if (cand.empty()) throw std::invalid_argument("the exemplar's mask leaves no pixel to copy");
    cv::Mat C(static_cast<int>(cand.size()), dims, CV_32F);
    for (int i = 0; i < C.rows; ++i) gather(E, hasCoarse ? &ex[l + 1] : nullptr, cand[i].x, cand[i].y, off, false, C.ptr<float>(i));
    std::unique_ptr<Tsvq> tree;
    if (o.search == NeighborhoodSearch::Tsvq) tree = std::make_unique<Tsvq>(C, o.seed + l);
    cv::Mat cov;
    if (!o.coverage.empty()) cv::resize(o.coverage, cov, sizes[l], 0, 0, cv::INTER_NEAREST);
    // Where each output pixel was copied from (exemplar coordinates), for the
    // coherence candidates; the noise's sources are unknown (-1). Hertzmann et
    // al.'s rule: a coherent candidate wins unless the appearance match is
    // better by more than the factor, which shrinks towards coarse levels.
    src[l] = cv::Mat(sizes[l], CV_32SC2, cv::Scalar(-1, -1));
    cv::Mat candIndex(E.size(), CV_32S, cv::Scalar(-1));
    for (int i = 0; i < static_cast<int>(cand.size()); ++i) candIndex.at<int>(cand[i]) = i;
    const float coherenceFactor = 1.0f + float(o.coherence) / float(1 << l);
    std::vector<float> q(dims);
    std::vector<int> coherent;
    const cv::Mat* coarseOut = hasCoarse ? &out[l + 1] : nullptr;
    for (int y = 0; y < out[l].rows; ++y) {
      for (int x = 0; x < out[l].cols; ++x) {
        if (!cov.empty() && !cov.at<unsigned char>(y, x)) continue;
        gather(out[l], coarseOut, x, y, off, o.tileable, q.data());
        int best = 0;
        float bestD = std::numeric_limits<float>::max();
        if (tree) {
          best = tree->nearest(q.data(), kTsvqLeaves);
          bestD = distance2(q.data(), C.ptr<float>(best), dims);
        } else {
          for (int i = 0; i < C.rows; ++i) {
            const float dd = distance2(q.data(), C.ptr<float>(i), dims);
            if (dd < bestD) {
              bestD = dd;
              best = i;
            }
          }
        }
        if (o.coherence > 0) {
          const CoherentMatch c = bestCoherent(q.data(), C, candIndex, src[l], hasCoarse ? &src[l + 1] : nullptr, x, y, off, o.tileable, coherent);
          if (c.index >= 0 && c.distance <= bestD * coherenceFactor) best = c.index;
        }
        out[l].at<cv::Vec3f>(y, x) = E.at<cv::Vec3f>(cand[best].y, cand[best].x);
        src[l].at<cv::Vec2i>(y, x) = cv::Vec2i(cand[best].x, cand[best].y);
      }
      done += out[l].cols;
      if (o.progress) o.progress(done / work);
    }
  }
  cv::Mat result = out[0];
  if (!o.coverage.empty()) result.setTo(cv::Scalar(0, 0, 1), o.coverage == 0);
  forEachPixel<cv::Vec3f>(result, [](cv::Vec3f& n) {
    const float len = std::sqrt(n.dot(n));
    n = len > 1e-6f ? n / len : cv::Vec3f(0, 0, 1);
  });
  return result;
}

double neighborhoodMatchError(const cv::Mat& exemplar, const cv::Mat& output, int neighborhood) {
  const Offsets off = makeOffsets(neighborhood, false);
  const int dims = 3 * static_cast<int>(off.current.size());
  cv::Mat C(exemplar.rows * exemplar.cols, dims, CV_32F);
  for (int y = 0; y < exemplar.rows; ++y)
    for (int x = 0; x < exemplar.cols; ++x) gather(exemplar, nullptr, x, y, off, false, C.ptr<float>(y * exemplar.cols + x));
  std::vector<double> rowSum(output.rows, 0.0);
  skg::parallelFor(cv::Range(0, output.rows), [&](const cv::Range& r) {
    std::vector<float> q(dims);
    for (int y = r.start; y < r.end; ++y)
      for (int x = 0; x < output.cols; ++x) {
        gather(output, nullptr, x, y, off, false, q.data());
        float best = std::numeric_limits<float>::max();
        for (int i = 0; i < C.rows; ++i) best = std::min(best, distance2(q.data(), C.ptr<float>(i), dims));
        rowSum[y] += best;
      }
  });
  return std::accumulate(rowSum.begin(), rowSum.end(), 0.0) / double(output.total());
}

}  // namespace skg
