#include "PatchSynthesis.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "TextureMetrics.h"
#include "common/SplitMix.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

// Auto half turn only for an exemplar whose turned copy has a histogram of
// normals within this of its own: mixing in a copy at distance d moves the
// output's histogram by about d / 2, kept within a third of the 0.10 that
// issue #17 allows the whole synthesis. Measured (halfTurnAsymmetry):
// VirtualMold regions at 64-128 px 0.021-0.060; DiLiGenT captures (cat, pot1,
// reading, flattened) 0.025-0.156, their photographs' light leaving a
// direction in the walls.
constexpr double kHalfTurnAsymmetry = 0.07;

// Normals (any shape of CV_32FC3) as a half turn leaves them: x and y negated.
cv::Mat tiltNegated(const cv::Mat& normals) {
  cv::Mat turned;
  cv::multiply(normals, cv::Scalar(-1.0, -1.0, 1.0), turned);
  return turned;
}

struct Grid {
  std::vector<int> xs, ys;  // top-left corner of each column / row of patches, canvas coordinates
  int canvasW = 0, canvasH = 0;
  bool torus = false;
};

// Patch corners: every step pixels on an enlarged canvas (cropped at the end),
// or, for a torus, spread evenly so the last patch overlaps the first.
std::vector<int> corners(int size, int patch, int step, bool torus, int& canvas) {
  std::vector<int> c;
  if (torus) {
    const int n = std::max(1, static_cast<int>(std::lround(double(size) / step)));
    for (int i = 0; i < n; ++i) c.push_back(static_cast<int>(std::floor(double(i) * size / n)));
    canvas = size;
  } else {
    const int n = std::max(1, static_cast<int>(std::ceil(double(size - (patch - step)) / step)));
    for (int i = 0; i < n; ++i) c.push_back(i * step);
    canvas = c.back() + patch;
  }
  return c;
}

class Quilter {
public:
  Quilter(const cv::Mat& ex, const cv::Mat& mask, const PatchSynthesisOptions& o) : ex_(ex), o_(o) {
    P_ = o.patch;
    O_ = o.overlap > 0 ? o.overlap : std::max(2, P_ / 4);
    if (O_ >= P_) throw std::invalid_argument("the overlap must be smaller than the patch");
    const int step = P_ - O_;
    grid_.torus = o.tileable;
    grid_.xs = corners(o.width, P_, step, o.tileable, grid_.canvasW);
    grid_.ys = corners(o.height, P_, step, o.tileable, grid_.canvasH);
    // Valid source corners: the whole window inside the exemplar's mask.
    const cv::Mat valid = mask.empty() ? cv::Mat(ex.size(), CV_8UC1, cv::Scalar(1)) : cv::Mat((mask > 0) / 255);
    cv::Mat integral;
    cv::integral(valid, integral, CV_32S);
    validCorner_ = cv::Mat(ex.size(), CV_8UC1, cv::Scalar(0));
    for (int v = 0; v + P_ <= ex.rows; ++v)
      for (int u = 0; u + P_ <= ex.cols; ++u) {
        const int sum = integral.at<int>(v + P_, u + P_) - integral.at<int>(v, u + P_) - integral.at<int>(v + P_, u) + integral.at<int>(v, u);
        if (sum == P_ * P_) {
          sources_.emplace_back(u, v);
          validCorner_.at<unsigned char>(v, u) = 1;
        }
      }
    if (sources_.empty()) throw std::invalid_argument("the exemplar has no fully valid " + std::to_string(P_) + "x" + std::to_string(P_) + " window");
    usage_ = cv::Mat(ex.size(), CV_32F, cv::Scalar(0));
    canvas_ = cv::Mat(grid_.canvasH, grid_.canvasW, CV_32FC3, cv::Scalar(0, 0, 1));
    filled_ = cv::Mat(grid_.canvasH, grid_.canvasW, CV_8UC1, cv::Scalar(0));
    placedSource_.assign(grid_.xs.size() * grid_.ys.size(), cv::Point(-1, -1));
  }

  cv::Mat run() {
    const std::vector<int> order = placementOrder();
    for (std::size_t k = 0; k < order.size(); ++k) {
      place(order[k]);
      if (o_.progress && (k % 16 == 0 || k + 1 == order.size())) o_.progress(double(k + 1) / order.size());
    }
    // The canvas is the output when the grid fits it exactly; otherwise the
    // output is its top-left corner, copied so the rest is freed.
    cv::Mat out = canvas_.size() == cv::Size(o_.width, o_.height) ? canvas_ : canvas_(cv::Rect(0, 0, o_.width, o_.height)).clone();
    canvas_.release();
    if (!o_.coverage.empty()) out.setTo(cv::Scalar(0, 0, 1), o_.coverage == 0);
    return out;
  }

private:
  int cols() const { return static_cast<int>(grid_.xs.size()); }
  int rows() const { return static_cast<int>(grid_.ys.size()); }
  int wrapX(int x) const { return grid_.torus ? (x % grid_.canvasW + grid_.canvasW) % grid_.canvasW : x; }
  int wrapY(int y) const { return grid_.torus ? (y % grid_.canvasH + grid_.canvasH) % grid_.canvasH : y; }

  // Scanline order without coverage; with it, the cells that touch the
  // coverage in order of distance from the seed point (growth outward).
  std::vector<int> placementOrder() const {
    std::vector<int> order;
    if (o_.coverage.empty()) {
      for (int i = 0; i < cols() * rows(); ++i) order.push_back(i);
      return order;
    }
    const double sx = o_.seedPoint.x * o_.width, sy = o_.seedPoint.y * o_.height;
    std::vector<std::pair<double, int>> cells;
    for (int j = 0; j < rows(); ++j)
      for (int i = 0; i < cols(); ++i) {
        const cv::Rect r(grid_.xs[i], grid_.ys[j], P_, P_);
        const cv::Rect inImage = r & cv::Rect(0, 0, o_.width, o_.height);
        if (inImage.empty() || cv::countNonZero(o_.coverage(inImage)) == 0) continue;
        double dx = r.x + P_ / 2.0 - sx, dy = r.y + P_ / 2.0 - sy;
        if (grid_.torus) {
          dx = std::min(std::abs(dx), o_.width - std::abs(dx));
          dy = std::min(std::abs(dy), o_.height - std::abs(dy));
        }
        cells.emplace_back(dx * dx + dy * dy, j * cols() + i);
      }
    std::stable_sort(cells.begin(), cells.end());
    for (const auto& c : cells) order.push_back(c.second);
    return order;
  }

  void place(int cell) {
    const int ci = cell % cols(), cj = cell / cols();
    const int x0 = grid_.xs[ci], y0 = grid_.ys[cj];
    // The window's already-placed pixels constrain the choice.
    std::vector<int> constrained;  // offsets dy * P + dx
    std::vector<float> target;     // their current values
    for (int dy = 0; dy < P_; ++dy)
      for (int dx = 0; dx < P_; ++dx) {
        const int x = wrapX(x0 + dx), y = wrapY(y0 + dy);
        if (!filled_.at<unsigned char>(y, x)) continue;
        constrained.push_back(dy * P_ + dx);
        const cv::Vec3f v = canvas_.at<cv::Vec3f>(y, x);
        target.insert(target.end(), {v[0], v[1], v[2]});
      }
    // Per-patch random stream: independent of thread scheduling.
    SplitMix rng(o_.seed * 1000003ull + static_cast<std::uint64_t>(cell));
    std::vector<cv::Point> cand;
    const int nRandom = constrained.empty() ? 1 : o_.candidates;
    for (int k = 0; k < nRandom; ++k) cand.push_back(sources_[rng.below(static_cast<int>(sources_.size()))]);
    addCoherentCandidates(ci, cj, cand);
    cv::Point chosen = cand.front();
    if (!constrained.empty()) chosen = choose(cand, constrained, target, rng);
    placedSource_[cell] = chosen;
    recordUse(chosen);
    paste(ci, cj, chosen);
  }

  // Candidates continuing each placed neighbour's source (and one pixel
  // around it): they tend to join seamlessly.
  void addCoherentCandidates(int ci, int cj, std::vector<cv::Point>& cand) const {
    const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
      int ni = ci + di[k], nj = cj + dj[k];
      if (grid_.torus) {
        ni = (ni + cols()) % cols();
        nj = (nj + rows()) % rows();
      }
      if (ni < 0 || nj < 0 || ni >= cols() || nj >= rows()) continue;
      const cv::Point src = placedSource_[nj * cols() + ni];
      if (src.x < 0) continue;
      int offX = grid_.xs[ci] - grid_.xs[ni], offY = grid_.ys[cj] - grid_.ys[nj];
      if (grid_.torus) {
        if (offX > grid_.canvasW / 2) offX -= grid_.canvasW;
        if (offX < -grid_.canvasW / 2) offX += grid_.canvasW;
        if (offY > grid_.canvasH / 2) offY -= grid_.canvasH;
        if (offY < -grid_.canvasH / 2) offY += grid_.canvasH;
      }
      for (int jy = -1; jy <= 1; ++jy)
        for (int jx = -1; jx <= 1; ++jx) {
          const cv::Point p = src + cv::Point(offX + jx, offY + jy);
          if (p.x >= 0 && p.y >= 0 && p.x + P_ <= ex_.cols && p.y + P_ <= ex_.rows && validCorner_.at<unsigned char>(p.y, p.x))
            cand.push_back(p);
        }
    }
  }

  cv::Point choose(const std::vector<cv::Point>& cand, const std::vector<int>& offs, const std::vector<float>& target, SplitMix& rng) const {
    std::vector<float> err(cand.size());
    // The constrained pixels as runs along rows (offset in floats from the
    // candidate's corner, length): the sum below visits them in the same
    // order as one pixel at a time, so the errors are the same to the bit,
    // without a division and a row lookup per pixel.
    struct Run {
      std::ptrdiff_t offset;
      int length;
    };
    std::vector<Run> runs;
    const std::ptrdiff_t rowFloats = static_cast<std::ptrdiff_t>(ex_.step1());
    for (std::size_t k = 0; k < offs.size(); ++k) {
      const int dy = offs[k] / P_, dx = offs[k] - dy * P_;
      if (k > 0 && offs[k] == offs[k - 1] + 1 && dx != 0) {
        ++runs.back().length;
        continue;
      }
      runs.push_back({dy * rowFloats + 3 * dx, 1});
    }
    // Errors only grow as pixels are added, and the choice keeps only those
    // within (1 + tolerance) of the best: a candidate whose partial error
    // already passes that bound for the best error found so far (which can
    // only fall) is out whatever its remaining pixels, and is not finished
    // (its error is left at infinity). The set kept, and so the output, is
    // the same as with every error complete, whatever the threads' order.
    auto factor = [&](int c) { return 1.0f + o_.reusePenalty * usage_.at<float>(cand[c].y, cand[c].x); };
    auto boundFor = [&](float best) { return best * float(1.0 + o_.tolerance) + 1e-9f; };
    std::atomic<float> bestSoFar{std::numeric_limits<float>::infinity()};
    auto offerBest = [&](float e) {
      float cur = bestSoFar.load(std::memory_order_relaxed);
      while (e < cur && !bestSoFar.compare_exchange_weak(cur, e, std::memory_order_relaxed)) {
      }
    };
    // Four candidates at a time: four independent sums (each still in the
    // pixels' order) keep the adder busy where one sum waits on itself.
    constexpr int kLanes = 4;
    const int groups = (static_cast<int>(cand.size()) + kLanes - 1) / kLanes;
    // The coherent candidates (last in the list) usually fit best: scored
    // first, they set a tight bound early.
    skg::parallelFor(cv::Range(0, groups), [&](const cv::Range& r) {
      for (int gi = r.start; gi < r.end; ++gi) {
        const int g = groups - 1 - gi;
        const int first = g * kLanes, lanes = std::min(kLanes, static_cast<int>(cand.size()) - first);
        const float* corner[kLanes];
        float f[kLanes];
        for (int l = 0; l < kLanes; ++l) {
          const int c = first + std::min(l, lanes - 1);
          corner[l] = ex_.ptr<float>(cand[c].y) + 3 * cand[c].x;
          f[l] = factor(c);
        }
        float e[kLanes] = {0, 0, 0, 0};
        bool out = false;
        const float* t = target.data();
        for (const Run& run : runs) {
          const float* p[kLanes] = {corner[0] + run.offset, corner[1] + run.offset, corner[2] + run.offset, corner[3] + run.offset};
          for (int i = 0; i < run.length; ++i, t += 3) {
            for (int l = 0; l < kLanes; ++l) {
              const float a = p[l][0] - t[0], b = p[l][1] - t[1], d = p[l][2] - t[2];
              e[l] += a * a + b * b + d * d;
              p[l] += 3;
            }
          }
          const float bound = boundFor(bestSoFar.load(std::memory_order_relaxed));
          bool all = true;
          for (int l = 0; l < lanes; ++l) all = all && e[l] * f[l] > bound;
          if (all) {
            out = true;
            break;
          }
        }
        for (int l = 0; l < lanes; ++l) {
          // Sources near ones already used cost more (factor): without this
          // the choice drifts onto the few patches that match everything
          // (smooth ones), and the output repeats them and loses variety.
          err[first + l] = out ? std::numeric_limits<float>::infinity() : e[l] * f[l];
          if (!out) offerBest(err[first + l]);
        }
      }
    });
    const float best = *std::min_element(err.begin(), err.end());
    const float limit = best * float(1.0 + o_.tolerance) + 1e-9f;
    std::vector<int> good;
    for (int c = 0; c < static_cast<int>(cand.size()); ++c)
      if (err[c] <= limit) good.push_back(c);
    return cand[good[rng.below(static_cast<int>(good.size()))]];
  }

  void recordUse(cv::Point src) {
    const int r = P_ / 2;
    const cv::Rect box = cv::Rect(src.x - r, src.y - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, usage_.cols, usage_.rows);
    usage_(box) += 1.0f;
  }

  // Copies the patch in, keeping the old pixels on the far side of the
  // minimum-error cut through each overlap with a placed neighbour.
  void paste(int ci, int cj, cv::Point src) {
    const int x0 = grid_.xs[ci], y0 = grid_.ys[cj];
    cv::Mat errMap(P_, P_, CV_32F, cv::Scalar(0));
    cv::Mat oldMask(P_, P_, CV_8UC1, cv::Scalar(0));  // already placed
    for (int dy = 0; dy < P_; ++dy)
      for (int dx = 0; dx < P_; ++dx) {
        const int x = wrapX(x0 + dx), y = wrapY(y0 + dy);
        if (!filled_.at<unsigned char>(y, x)) continue;
        oldMask.at<unsigned char>(dy, dx) = 1;
        const cv::Vec3f d = canvas_.at<cv::Vec3f>(y, x) - ex_.at<cv::Vec3f>(src.y + dy, src.x + dx);
        errMap.at<float>(dy, dx) = d.dot(d);
      }
    cv::Mat keep(P_, P_, CV_8UC1, cv::Scalar(0));  // 1 = keep the old pixel
    // Overlap widths with the placed neighbours on each side.
    auto placed = [&](int i, int j) {
      if (grid_.torus) {
        i = (i + cols()) % cols();
        j = (j + rows()) % rows();
      }
      return i >= 0 && j >= 0 && i < cols() && j < rows() && placedSource_[j * cols() + i].x >= 0 && !(i == ci && j == cj);
    };
    auto overlapWith = [&](int delta, const std::vector<int>& cs, int index, int canvas) {
      const int n = static_cast<int>(cs.size());
      int other = index + delta;
      if (grid_.torus) other = (other + n) % n;
      if (other < 0 || other >= n) return 0;
      int gap = delta > 0 ? cs[other] - cs[index] : cs[index] - cs[other];
      if (grid_.torus) gap = (gap + canvas) % canvas;
      return std::clamp(P_ - gap, 0, P_);
    };
    if (placed(ci - 1, cj)) cutVertical(errMap, overlapWith(-1, grid_.xs, ci, grid_.canvasW), true, keep);
    if (placed(ci + 1, cj)) cutVertical(errMap, overlapWith(+1, grid_.xs, ci, grid_.canvasW), false, keep);
    if (placed(ci, cj - 1)) cutHorizontal(errMap, overlapWith(-1, grid_.ys, cj, grid_.canvasH), true, keep);
    if (placed(ci, cj + 1)) cutHorizontal(errMap, overlapWith(+1, grid_.ys, cj, grid_.canvasH), false, keep);
    keep &= oldMask;
    // Feather the seam over about a pixel so it does not read as a step,
    // except between two walls (blendAcrossSeam).
    cv::Mat alpha;
    keep.convertTo(alpha, CV_32F);
    cv::Mat soft;
    cv::blur(alpha, soft, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    for (int dy = 0; dy < P_; ++dy)
      for (int dx = 0; dx < P_; ++dx) {
        const int x = wrapX(x0 + dx), y = wrapY(y0 + dy);
        if (x >= grid_.canvasW || y >= grid_.canvasH) continue;
        const float a = oldMask.at<unsigned char>(dy, dx) ? soft.at<float>(dy, dx) : 0.0f;
        const cv::Vec3f n = ex_.at<cv::Vec3f>(src.y + dy, src.x + dx);
        canvas_.at<cv::Vec3f>(y, x) = blendAcrossSeam(canvas_.at<cv::Vec3f>(y, x), n, a);
        filled_.at<unsigned char>(y, x) = 1;
      }
  }

  // Minimum-error vertical path through the `width` columns at the left (or
  // right) edge; pixels between the edge and the path keep their old values.
  void cutVertical(const cv::Mat& err, int width, bool left, cv::Mat& keep) const {
    if (width <= 0) return;
    const int x0 = left ? 0 : P_ - width;
    cv::Mat cost(P_, width, CV_32F);
    for (int x = 0; x < width; ++x) cost.at<float>(0, x) = err.at<float>(0, x0 + x);
    for (int y = 1; y < P_; ++y)
      for (int x = 0; x < width; ++x) {
        float best = cost.at<float>(y - 1, x);
        if (x > 0) best = std::min(best, cost.at<float>(y - 1, x - 1));
        if (x + 1 < width) best = std::min(best, cost.at<float>(y - 1, x + 1));
        cost.at<float>(y, x) = err.at<float>(y, x0 + x) + best;
      }
    int x = 0;
    for (int k = 1; k < width; ++k)
      if (cost.at<float>(P_ - 1, k) < cost.at<float>(P_ - 1, x)) x = k;
    for (int y = P_ - 1; y >= 0; --y) {
      if (left) {
        for (int k = 0; k < x; ++k) keep.at<unsigned char>(y, x0 + k) = 1;
      } else {
        for (int k = x + 1; k < width; ++k) keep.at<unsigned char>(y, x0 + k) = 1;
      }
      if (y == 0) break;
      int nx = x;
      for (int k = std::max(0, x - 1); k <= std::min(width - 1, x + 1); ++k)
        if (cost.at<float>(y - 1, k) < cost.at<float>(y - 1, nx)) nx = k;
      x = nx;
    }
  }

  void cutHorizontal(const cv::Mat& err, int height, bool top, cv::Mat& keep) const {
    if (height <= 0) return;
    cv::Mat errT = err.t(), keepT = keep.t();
    cutVertical(errT, height, top, keepT);
    keep = keepT.t();
  }

  const cv::Mat& ex_;
  const PatchSynthesisOptions& o_;
  int P_ = 32, O_ = 8;
  Grid grid_;
  std::vector<cv::Point> sources_;
  cv::Mat validCorner_;  // 1 where a patch may be taken (its window is fully valid)
  cv::Mat usage_;        // how many placed patches were taken near each source corner
  cv::Mat canvas_, filled_;
  std::vector<cv::Point> placedSource_;
};

}  // namespace

cv::Vec3f blendAcrossSeam(const cv::Vec3f& kept, const cv::Vec3f& placed, float keptWeight) {
  // Measured on the VirtualMold regions at 64-128 px, 4x growth, five seeds:
  // wall thresholds of 0.98 and 0.995 both fail more of issue #17's
  // thresholds than 0.99; always keeping the steeper normal (no feather on
  // walls or flat skin) fails twice as many.
  constexpr float kSeamWallZ = 0.99f;
  const bool walls = std::max(kept[2], placed[2]) < kSeamWallZ;
  const cv::Vec3f v = keptWeight <= 0.0f ? placed
                      : keptWeight >= 1.0f ? kept
                      : walls ? (kept[2] < placed[2] ? kept : placed)
                              : kept * keptWeight + placed * (1.0f - keptWeight);
  const float len = std::sqrt(v.dot(v));
  return len > 1e-6f ? v / len : placed;
}

double halfTurnAsymmetry(const cv::Mat& exemplar, const cv::Mat& mask) {
  cv::Mat valid;
  if (mask.empty()) {
    valid = exemplar.reshape(3, static_cast<int>(exemplar.total()));
  } else {
    for (int y = 0; y < exemplar.rows; ++y)
      for (int x = 0; x < exemplar.cols; ++x)
        if (mask.at<unsigned char>(y, x)) valid.push_back(exemplar.at<cv::Vec3f>(y, x));
  }
  if (valid.empty()) return 0.0;
  return histogramL1(valid, tiltNegated(valid));
}

cv::Mat synthesizePatches(const cv::Mat& exemplar, const cv::Mat& mask, const PatchSynthesisOptions& o) {
  if (exemplar.type() != CV_32FC3) throw std::invalid_argument("the exemplar must be a float32 xyz normal map");
  if (o.width < 1 || o.height < 1) throw std::invalid_argument("the output size must be positive");
  if (!o.coverage.empty() && (o.coverage.type() != CV_8UC1 || o.coverage.size() != cv::Size(o.width, o.height)))
    throw std::invalid_argument("the coverage mask must be 8-bit and the size of the output");
  const int patch = o.patch, side = std::min(exemplar.cols, exemplar.rows);
  if (patch < 4 || patch > side)
    throw std::invalid_argument("patch size " + std::to_string(patch) + " must be between 4 and the exemplar's side (" + std::to_string(side) + ")");
  const bool halfTurn = o.halfTurn == PatchSynthesisOptions::HalfTurn::On ||
                        (o.halfTurn == PatchSynthesisOptions::HalfTurn::Auto && side <= 4 * patch && halfTurnAsymmetry(exemplar, mask) <= kHalfTurnAsymmetry);
  if (!halfTurn) {
    Quilter q(exemplar, mask, o);
    return q.run();
  }
  // The exemplar and its half-turned copy side by side, a masked-out column
  // between them so that no window spans both.
  const cv::Mat whole = mask.empty() ? cv::Mat(exemplar.size(), CV_8UC1, cv::Scalar(255)) : mask;
  cv::Mat flipped, turnedMask;
  cv::flip(exemplar, flipped, -1);
  const cv::Mat turned = tiltNegated(flipped);
  cv::flip(whole, turnedMask, -1);
  cv::Mat both, bothMask;
  cv::hconcat(std::vector<cv::Mat>{exemplar, cv::Mat(exemplar.rows, 1, CV_32FC3, cv::Scalar(0, 0, 1)), turned}, both);
  cv::hconcat(std::vector<cv::Mat>{whole, cv::Mat(exemplar.rows, 1, CV_8UC1, cv::Scalar(0)), turnedMask}, bothMask);
  Quilter q(both, bothMask, o);
  return q.run();
}

}  // namespace skg
