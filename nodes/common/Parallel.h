#pragma once
// The kernels' parallel loop: cv::parallel_for_ over a range of rows (or any
// index range), with the happens-before edges it provides stated to
// ThreadSanitizer.
//
// OpenCV runs the body on Debian's libtbb, which is not instrumented, so
// ThreadSanitizer cannot see that every stripe starts after the caller's
// writes (the inputs, the output's allocation) and that the caller resumes
// after every stripe: a TSan cook reports races on the output image and on
// the caller's stack that cannot happen. Each stripe acquires what the caller
// released before the loop and releases what the caller acquires after it
// (graph_runtime/ThreadHandoff.h); stripes are not ordered among themselves,
// so two stripes writing the same pixel are still reported. Without
// ThreadSanitizer this is cv::parallel_for_ itself.

#include <opencv2/core.hpp>

#include "graph_runtime/ThreadHandoff.h"

namespace skg {

template <class Body>
void parallelFor(const cv::Range& range, Body&& body, double nstripes = -1.0) {
  const char started = 0, finished = 0;  // their addresses name the two edges
  handoffRelease(&started);
  cv::parallel_for_(
      range,
      [&](const cv::Range& stripe) {
        handoffAcquire(&started);
        body(stripe);
        handoffRelease(&finished);
      },
      nstripes);
  handoffAcquire(&finished);
}

}  // namespace skg
