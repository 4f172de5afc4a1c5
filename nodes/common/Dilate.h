#pragma once
// Growing a map's covered texels outward ring by ring, each new texel made
// from its covered 8-neighbours: what keeps mip levels and bilinear fetches
// at an island's edge from reading the empty background. The tangent-space
// bake pads its normals this way, the default head its albedo.

#include <cstdint>

#include <opencv2/core.hpp>

#include "Parallel.h"

namespace skg {

// `rings` rings grown into the texels `coverage` (CV_8UC1, 0 = empty) does
// not cover. For each empty texel with a covered neighbour, `add(sum, pixel)`
// folds in each covered neighbour's pixel (a Sum starting at Sum{}), rows
// and then columns from the top left, and `finish(sum, count)` gives the new
// pixel; the texel's coverage becomes `mark`. A ring reads only the texels
// covered before it and writes only the others, so it runs in place.
template <typename Pixel, typename Sum, typename Add, typename Finish>
void growCoverage(cv::Mat& image, cv::Mat& coverage, int rings, std::uint8_t mark, Add add, Finish finish) {
  cv::Mat previous;
  for (int ring = 0; ring < rings; ++ring) {
    coverage.copyTo(previous);
    skg::parallelFor(cv::Range(0, image.rows), [&](const cv::Range& r) {
      for (int y = r.start; y < r.end; ++y) {
        const std::uint8_t* prevRow = previous.ptr<std::uint8_t>(y);
        for (int x = 0; x < image.cols; ++x) {
          if (prevRow[x]) continue;
          Sum sum{};
          int n = 0;
          for (int dy = -1; dy <= 1; ++dy) {
            const int yy = y + dy;
            if (yy < 0 || yy >= image.rows) continue;
            const std::uint8_t* pr = previous.ptr<std::uint8_t>(yy);
            const Pixel* ir = image.ptr<Pixel>(yy);
            for (int dx = -1; dx <= 1; ++dx) {
              const int xx = x + dx;
              if (xx < 0 || xx >= image.cols || !pr[xx]) continue;
              add(sum, ir[xx]);
              ++n;
            }
          }
          if (!n) continue;
          image.at<Pixel>(y, x) = finish(sum, n);
          coverage.at<std::uint8_t>(y, x) = mark;
        }
      }
    });
  }
}

}  // namespace skg
