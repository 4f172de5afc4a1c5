#pragma once
// Normal maps on disk: (n + 1) / 2 per component in the file's range, with
// the OpenGL (+Y, "green up") or DirectX (-Y) convention, or raw floats.

#include <opencv2/core.hpp>

namespace skg {

enum class NormalConvention { OpenGL, DirectX };

// Unit normals (CV_32FC3) -> encoded values in [0, 1].
cv::Mat encodeNormals(const cv::Mat& normals, NormalConvention convention);
// Encoded [0, 1] values (3 or more channels; extra ones ignored) -> unit normals.
cv::Mat decodeNormals(const cv::Mat& encoded, NormalConvention convention);
// Raw float xyz (3 or more channels) -> unit normals in the OpenGL convention.
cv::Mat normalizeNormals(const cv::Mat& xyz, NormalConvention convention);

}  // namespace skg
