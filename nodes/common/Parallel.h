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

#include <type_traits>

#include <opencv2/core.hpp>

#include "graph_runtime/ThreadHandoff.h"

namespace skg {

// The loop body is a ParallelLoopBody on the caller's stack rather than the
// lambda overload: that one wraps the body in a std::function which OpenCV
// destroys before it returns, after the stripes' last release but before the
// caller's acquire, so the stripes' reads of it would be reported.
template <class Body>
class HandedOffLoop final : public cv::ParallelLoopBody {
public:
  explicit HandedOffLoop(Body& body) : body_(body) {}
  void operator()(const cv::Range& stripe) const override {
    handoffAcquire(&started_);
    body_(stripe);
    handoffRelease(&finished_);
  }
  void run(const cv::Range& range, double nstripes) const {
    handoffRelease(&started_);
    cv::parallel_for_(range, *this, nstripes);
    handoffAcquire(&finished_);
  }

private:
  Body& body_;
  const char started_ = 0, finished_ = 0;  // their addresses name the two edges
};

template <class Body>
void parallelFor(const cv::Range& range, Body&& body, double nstripes = -1.0) {
  HandedOffLoop<std::remove_reference_t<Body>>(body).run(range, nstripes);
}

// fn(pixel) for every pixel of a 2-D image, rows in parallel: what
// cv::Mat::forEach does, but through parallelFor. forEach runs our lambda on
// OpenCV's threads with no stated handoff, so ThreadSanitizer reports the
// stripes' reads of the matrix header (and of pixels the caller wrote) as
// races whenever those were written by instrumented code, as SkinGraph's image
// allocator (graph_runtime/ImageAllocator.h) writes the steps.
template <class Pixel, class Fn>
void forEachPixel(cv::Mat& image, Fn&& fn) {
  CV_Assert(image.dims <= 2 && image.elemSize() == sizeof(Pixel));
  const int cols = image.cols;
  parallelFor(cv::Range(0, image.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      Pixel* row = image.ptr<Pixel>(y);
      for (int x = 0; x < cols; ++x) fn(row[x]);
    }
  });
}

}  // namespace skg
