#pragma once
// A map cut into square tiles, row-major: the grid that partial results
// (ComputeContext.h) and tile keys on values (NormalMapValue::tileKeys) are
// counted over. Edge tiles are cut to the map.

#include <algorithm>
#include <cstddef>

#include <opencv2/core.hpp>

namespace skg {

struct TileGrid {
  cv::Size size;  // the map, in texels
  int tile = 1;   // texels a side

  int across() const { return (size.width + tile - 1) / tile; }
  int down() const { return (size.height + tile - 1) / tile; }
  int count() const { return across() * down(); }
  // Tile t's texels.
  cv::Rect rect(int t) const {
    return cv::Rect((t % across()) * tile, (t / across()) * tile, tile, tile) & cv::Rect(0, 0, size.width, size.height);
  }
  // The tiles (as columns x, rows y of the grid) that texels of `pixels`
  // grown by `margin` fall in; empty when none does.
  cv::Rect cellsNear(const cv::Rect& pixels, int margin) const {
    const cv::Rect grown = cv::Rect(pixels.x - margin, pixels.y - margin, pixels.width + 2 * margin, pixels.height + 2 * margin) &
                           cv::Rect(0, 0, size.width, size.height);
    if (grown.empty()) return {};
    const int c0 = grown.x / tile, r0 = grown.y / tile;
    return cv::Rect(c0, r0, (grown.x + grown.width - 1) / tile - c0 + 1, (grown.y + grown.height - 1) / tile - r0 + 1);
  }
  std::size_t index(int column, int row) const { return std::size_t(row) * std::size_t(across()) + std::size_t(column); }
};

}  // namespace skg
