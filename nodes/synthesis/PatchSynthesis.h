#pragma once
// The fast synthesis method: image quilting (Efros & Freeman 2001) adapted
// to unit-normal maps, with the growth order, coverage and wrap-around the
// face assembly needs.
//
// The output is covered by a grid of overlapping square patches copied from
// the exemplar. Each patch is chosen among a few hundred candidates (random
// exemplar positions plus the positions that continue its placed neighbours'
// sources) by the squared difference over the pixels already placed in its
// window, picked at random among those within a tolerance of the best (so
// the output neither tiles nor collapses onto one favourite patch), and is
// joined to each placed neighbour along the minimum-error path through their
// overlap (dynamic programming), feathered over a pixel (except where both
// sides are walls: there the steeper normal stays), renormalised.
// Copying whole patches keeps pores, cells and furrows intact: coherence-only
// pixel methods drift to flat skin on sparse pore patterns, this cannot.

#include <cstdint>
#include <functional>

#include <opencv2/core.hpp>

namespace skg {

struct PatchSynthesisOptions {
  int width = 512, height = 512;
  std::uint64_t seed = 1;
  int patch = 32;            // patch side, pixels
  int overlap = 0;           // 0: patch / 4
  int candidates = 400;      // random candidates per patch (coherent ones are added)
  double tolerance = 0.15;   // pick among candidates within (1 + tolerance) x the best error
  // Each earlier use of a source within half a patch multiplies a candidate's
  // error by (1 + reusePenalty x uses) (keeps variety, prevents repetition).
  float reusePenalty = 0.3f;
  // Also draw patches from the exemplar turned by 180 degrees (its relief
  // turned over in the plane: positions and the normals' x and y negated).
  // Skin's pores, cells and wrinkles look the same turned half round (a
  // wrinkle stays horizontal, a cell stays a cell), so the turned copy is more
  // of the same skin, and a small exemplar gets twice the windows to choose
  // from. Auto: on when the exemplar's shorter side is at most four patches
  // (128 px at patch 32), where the output otherwise repeats its few windows
  // (docs/synthesis.md, "Small exemplars"), and the exemplar is close to
  // symmetric under the turn (halfTurnAsymmetry <= 0.07: a capture whose
  // lights left a direction in its walls is not). Off for relief with a
  // direction that turning would reverse (scales, a combed texture).
  enum class HalfTurn { Auto, Off, On };
  HalfTurn halfTurn = HalfTurn::Auto;
  bool tileable = false;     // the output wraps seamlessly (a torus)
  cv::Mat coverage;          // optional CV_8UC1 width x height: grow only where set
  cv::Point2d seedPoint{0.5, 0.5};  // where growth starts, in [0,1]^2 of the output (with coverage)
  // Called between patches with the fraction done; may throw to cancel.
  std::function<void(double)> progress;
};

// exemplar: CV_32FC3 unit normals; mask: empty or CV_8UC1 (patches only from
// fully valid windows). Returns CV_32FC3 unit normals of width x height;
// where coverage is unset the result is (0, 0, 1).
cv::Mat synthesizePatches(const cv::Mat& exemplar, const cv::Mat& mask, const PatchSynthesisOptions& options);

// One pixel of a patch being pasted: the kept (old) and the placed patch's
// unit normals, the kept one's weight in [0, 1] (0: the placed pixel, away
// from the seam; 1: the old pixel stays), renormalised (the exemplar's float
// normals are not exactly unit). Where both tilt by more than about 8
// degrees (z < 0.99) and the weight is strictly between, the steeper of the two, since the mean of two walls tilted different
// ways is a flatter pixel that breaks the furrow or the cell network the seam
// crosses; otherwise their weighted mean, renormalised.
cv::Vec3f blendAcrossSeam(const cv::Vec3f& kept, const cv::Vec3f& placed, float keptWeight);

// How far the exemplar's normals (within the mask) are from symmetric under a
// half turn: histogramL1 (TextureMetrics.h) between them and themselves with
// x and y negated. 0 for a symmetric relief.
double halfTurnAsymmetry(const cv::Mat& exemplar, const cv::Mat& mask);

}  // namespace skg
