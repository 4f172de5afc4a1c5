#pragma once
// Wei & Levoy (2000) multiresolution texture synthesis, the paper's method:
// the reference for small cases and tests (the fast method for production
// sizes is PatchSynthesis.h).
//
// Gaussian pyramids of the exemplar and the output; the output starts as
// noise drawn from the exemplar's own pixels (histogram-equalised noise);
// coarse to fine and in scanline order, each output pixel takes the exemplar
// pixel whose neighbourhood is most similar: the causal half of an N x N
// window on the current level plus the full 3 x 3 window on the coarser one.
// The search is exhaustive (exact) or through a tree-structured vector
// quantiser (TSVQ, as in the paper): a binary tree of 2-means clusters of the
// exemplar's neighbourhoods, descended to a leaf that is searched exactly.

#include <cstdint>
#include <functional>

#include <opencv2/core.hpp>

namespace skg {

enum class NeighborhoodSearch { Exhaustive, Tsvq };

struct WeiLevoyOptions {
  int width = 128, height = 128;
  std::uint64_t seed = 1;
  int levels = 0;        // 0: as many as keep the coarsest exemplar level >= 16 px (at most 5)
  int neighborhood = 7;  // odd side of the current level's window
  NeighborhoodSearch search = NeighborhoodSearch::Tsvq;
  bool tileable = false;  // toroidal neighbourhoods: the output wraps
  // Coherence (Ashikhmin 2001, with the rule of Hertzmann et al. 2001): the
  // sources of the already synthesised neighbours (shifted back) and of the
  // coarser level compete with the best appearance match, and win unless it
  // is better by more than a factor 1 + coherence / 2^level (squared
  // distances; level 0 the finest). 0 is the paper's method exactly.
  double coherence = 5.0;
  cv::Mat coverage;       // optional CV_8UC1 width x height: only these pixels are synthesised
  std::function<void(double)> progress;  // may throw to cancel
};

// exemplar: CV_32FC3 unit normals; mask: empty or CV_8UC1 (masked exemplar
// pixels are never chosen). Returns CV_32FC3 unit normals.
cv::Mat synthesizeWeiLevoy(const cv::Mat& exemplar, const cv::Mat& mask, const WeiLevoyOptions& options);

// What synthesizeWeiLevoy will do for an exemplar of this size, without doing
// it (graph_runtime/CostLimits.h): the neighbourhood distance terms it will
// evaluate (one float subtract-multiply-add each) and its peak working memory.
struct WeiLevoyWork {
  double distanceTerms = 0.0;
  double bytes = 0.0;
  int levels = 0;
};
WeiLevoyWork estimateWeiLevoyWork(cv::Size exemplar, const WeiLevoyOptions& options);

// Mean over the output's finest level of the squared distance between each
// pixel's neighbourhood and its best exemplar match (exhaustive): how well a
// result satisfies the Wei-Levoy objective, to compare searches.
double neighborhoodMatchError(const cv::Mat& exemplar, const cv::Mat& output, int neighborhood);

}  // namespace skg
