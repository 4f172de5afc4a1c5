#pragma once
// The embedded default head: a sculpted adult head and neck made in code, with
// a UV atlas of conformal islands and a procedural skin-tone albedo, so the
// default graph, the tests and the README's run command need no data files.
//
// Shape (HeadShape.h): a signed distance field of smooth unions and carvings
// (cranium and brow ridge, eye sockets with closed lids over the eyeballs,
// nose with alae and nostrils, cheekbones, lips and mouth line, chin and jaw,
// ears with helix, scapha, concha and lobe, the neck to the top of the
// shoulders), meshed by surface nets at `cellMm` (SurfaceNets.h): about 53k
// vertices, closed, manifold, genus 0 (the rounded cut under the shoulders
// closes it), normals from the field's gradient.
//
// UV layout (UvAtlas.h), on a 4096 x 2048 map (v up):
//   face   one island from the forehead (into the hair) to under the chin and
//          from ear to ear: the head behind the ears' roots (|azimuth| >
//          kFaceSeamAzimuth about the head's vertical axis) and above
//          kFaceTopY is cut off along a line behind each ear and over the crown;
//   back   the back of the head and the crown, down to the nape, opened up its
//          mid-line from the nape;
//   neck   the neck and shoulders, cut under the chin and at the nape where
//          they meet the head (the field's part boundary), and up its back;
//   ears   one island each, cut round the root (the part boundary);
//   cap    the cut under the shoulders (not skin), at a low density.
// Each island is a least-squares conformal map (texels stay square); the face
// is packed first, the rest beside it at their charts' densities below.

#include <cstdint>

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct HeadOptions {
  double cellMm = 2.3;  // the meshing grid's spacing (checked sound at 2.1-2.5; thin creases may pinch much below)
  std::size_t targetVertices = 24000;  // simplified to about this many (0: the grid's mesh, about 53k)
  float scale = 1.0f;   // metres x scale
};

// The head's charts, as UvAtlas numbers them.
enum class HeadChart { Face = 0, Back, Neck, EarLeft, EarRight, Cap };
constexpr double kFaceSeamAzimuth = 96.0;   // degrees from the front, about the vertical axis at z = -0.012
constexpr double kFaceTopY = 0.095;        // metres: above it (in the hair) the crown joins the back
constexpr double kBackSeamTopY = 0.060;    // the back of the head opens along its midline from the nape up to here
// Texels per area of the other islands, relative to the face's. Where two
// islands meet, a step in texel size is a step in the grown structure's
// scale: the back and the neck are dense enough that the face's dense rim
// does not show against them (tests/preview/test_seam_visibility.cpp), the
// neck also because the chin's underside is seen at grazing angles. The
// ears fold most, so their thinnest texels lie furthest below their median;
// the cap is no skin.
constexpr double kRestDensity = 0.6, kNeckDensity = 0.8, kEarDensity = 0.5, kCapDensity = 0.02;

// How far above the bust's bounding-box centre its head is: an orbit camera's
// target for views of the head (presets/full_face.json's LafortuneViews, the
// editor's preview of the default head).
constexpr double kDefaultHeadTargetHeight = 0.048;

struct DefaultHead {
  MeshData mesh;
  std::vector<HeadChart> triangleChart;  // per triangle
};

// Deterministic for the same options; built once per process and options.
DefaultHead makeDefaultHeadWithCharts(const HeadOptions& options = {});
MeshData makeDefaultHead(const HeadOptions& options = {});

// The procedural skin-tone albedo (RGBA float, linear) of the default head's
// layout: alpha = 1 on texels the UV islands cover, 0 elsewhere (RegionMask
// uses it to know which texels the mesh uses); colour everywhere (the islands'
// borders extended outward for mipmapping, skin tone beyond).
cv::Mat makeHeadAlbedo(int width, int height, std::uint64_t seed);

// The UV of the default head's vertex nearest a point (at scale 1): where a
// surface point lies in the layout.
glm::vec2 defaultHeadUvNear(const glm::dvec3& point);

}  // namespace skg
