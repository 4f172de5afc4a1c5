#pragma once
// The 2D viewer's histogram: per-channel counts of the values as stored
// (float32), over [-1, 1] for normal maps and over [min(0, lowest),
// max(1, highest)] for images, so values above 1 (linear light) show. A
// map larger than about a million pixels is sampled on a regular grid, so
// the histogram stays a few milliseconds on the UI thread.

#include <vector>

#include <QWidget>
#include <opencv2/core.hpp>

namespace skg {

struct ChannelHistogram {
  double lo = 0, hi = 1;
  std::vector<std::vector<int>> counts;  // [channel][bin]
  long long samples = 0;                 // pixels counted
};

// Float32 images of 1-4 channels; anything else gives an empty histogram.
ChannelHistogram histogramOf(const cv::Mat& image, int bins, bool normals);

class HistogramWidget : public QWidget {
public:
  explicit HistogramWidget(QWidget* parent = nullptr);
  void setHistogram(ChannelHistogram h);
  const ChannelHistogram& histogram() const { return h_; }
  QSize sizeHint() const override { return {200, 56}; }

protected:
  void paintEvent(QPaintEvent*) override;

private:
  ChannelHistogram h_;
};

}  // namespace skg
