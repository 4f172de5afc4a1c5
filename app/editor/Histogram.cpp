#include "Histogram.h"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QPainterPath>

namespace skg {

ChannelHistogram histogramOf(const cv::Mat& image, int bins, bool normals) {
  ChannelHistogram h;
  if (image.empty() || image.depth() != CV_32F || image.channels() > 4 || bins < 1) return h;
  const int ch = image.channels();
  const int step = std::max(1, int(std::ceil(std::sqrt(double(image.total()) / 1e6))));  // <= ~1M samples
  if (normals) {
    h.lo = -1, h.hi = 1;
  } else {
    double lo = 0, hi = 1;
    for (int y = 0; y < image.rows; y += step) {
      const float* row = image.ptr<float>(y);
      for (int x = 0; x < image.cols; x += step)
        for (int c = 0; c < ch; ++c)
          if (const float v = row[x * ch + c]; std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    }
    h.lo = lo, h.hi = hi;
  }
  h.counts.assign(std::size_t(ch), std::vector<int>(std::size_t(bins), 0));
  const double scale = bins / (h.hi - h.lo);
  for (int y = 0; y < image.rows; y += step) {
    const float* row = image.ptr<float>(y);
    for (int x = 0; x < image.cols; x += step, ++h.samples)
      for (int c = 0; c < ch; ++c) {
        const float v = row[x * ch + c];
        if (!std::isfinite(v)) continue;
        const int b = std::clamp(int((v - h.lo) * scale), 0, bins - 1);
        ++h.counts[std::size_t(c)][std::size_t(b)];
      }
  }
  return h;
}

HistogramWidget::HistogramWidget(QWidget* parent) : QWidget(parent) {
  setObjectName("histogram");
  setMinimumHeight(40);
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
}

void HistogramWidget::setHistogram(ChannelHistogram h) {
  h_ = std::move(h);
  setToolTip(h_.counts.empty() ? QString()
                               : QString("histogram of %1 samples over [%2, %3]").arg(h_.samples).arg(h_.lo, 0, 'g', 4).arg(h_.hi, 0, 'g', 4));
  update();
}

void HistogramWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(24, 24, 26));
  if (h_.counts.empty()) return;
  int peak = 1;
  for (const auto& c : h_.counts) peak = std::max(peak, *std::max_element(c.begin(), c.end()));
  const QColor colours[4] = {QColor(230, 80, 80, 150), QColor(80, 210, 80, 150), QColor(90, 130, 240, 150), QColor(200, 200, 200, 150)};
  const bool grey = h_.counts.size() == 1;
  for (std::size_t c = 0; c < h_.counts.size(); ++c) {
    const auto& counts = h_.counts[c];
    QPainterPath path(QPointF(0, height()));
    for (std::size_t b = 0; b < counts.size(); ++b) {
      const double x0 = width() * double(b) / double(counts.size()), x1 = width() * double(b + 1) / double(counts.size());
      const double y = height() - (height() - 2) * std::sqrt(double(counts[b]) / peak);  // square root: the tails stay visible
      path.lineTo(x0, y);
      path.lineTo(x1, y);
    }
    path.lineTo(width(), height());
    p.fillPath(path, grey ? colours[3] : colours[std::min<std::size_t>(c, 3)]);
  }
  // Where 0 and 1 fall, when inside the range.
  p.setPen(QColor(255, 255, 255, 60));
  for (double mark : {0.0, 1.0})
    if (mark > h_.lo && mark < h_.hi) {
      const double x = width() * (mark - h_.lo) / (h_.hi - h_.lo);
      p.drawLine(QPointF(x, 0), QPointF(x, height()));
    }
}

}  // namespace skg
