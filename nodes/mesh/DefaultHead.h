#pragma once
// The embedded default head: a procedural human head mesh with a face-centric
// UV layout and a procedural skin-tone albedo, so the default graph, the tests
// and the README's run command need no data files.
//
// Shape. A surface over directions (azimuth phi, elevation eps) from the
// head's centre (phi = 0 faces +z, the viewer; y is up): an ellipsoidal
// cranium (15 x 22 x 19 cm) narrowing into the jaw and a neck, plus smooth
// features, each a bump or dent along the surface: brow ridge, eye sockets,
// nose (ridge, tip, wings), cheekbones, lips and mouth line, chin, ears.
//
// UV layout (v up). Two islands split at phi = +-75 deg (vertices duplicated
// there, positions and normals identical, so no shading seam): the face
// island, phi in [-75, 75] deg, takes u in [0.15, 0.85] and, for the face's
// elevations (-55..60 deg), v in [0.03, 0.97]: about 19 texels a degree
// across and 17 down on a 4096 x 2048 map, its width blended with cos(eps)
// so density stays nearly uniform across the face, which covers over half of
// the texture; the back of the head (hair) takes u in [0.87, 0.99] at a
// fraction of that density. Neck and crown rows fill the v margins.

#include <cstdint>

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct HeadOptions {
  int faceColumns = 90, backColumns = 36, rows = 100;  // 12,928 vertices by default
  float scale = 1.0f;                                   // metres x scale
};

MeshData makeDefaultHead(const HeadOptions& options = {});

// The procedural skin-tone albedo (RGBA float, linear): alpha = 1 on texels
// the UV islands cover, 0 elsewhere (RegionMask uses it to know which texels
// the mesh uses); colour everywhere (filled beyond the islands for mipmapping).
cv::Mat makeHeadAlbedo(int width, int height, std::uint64_t seed);

// Where a UV point lies on the head: (azimuth, elevation) in degrees, and
// whether it is inside an island. The inverse of the layout above.
bool headDirectionAt(double u, double v, double& azimuthDeg, double& elevationDeg);

}  // namespace skg
