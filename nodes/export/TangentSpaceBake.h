#pragma once
// Re-expressing a UV-aligned (texture-space) detail map as a MikkTSpace
// tangent-space normal map of a mesh's UV atlas: what Blender, Unreal,
// Unity, Substance, Marmoset and glTF clients shade with (docs/interop.md).
//
// Per texel of the output, the triangles are rasterised in UV space (texel
// centres; v up, row 0 at v = 1) and at each covered texel:
// - the world-space normal SkinGraph's own preview shades with: the
//   texture-space normal t sampled (bilinearly) from the detail map at the
//   texel's UV, taken through the interpolated paper frame,
//   n = normalize(t.x dU + t.y dV + t.z N_uv);
// - the interpolated MikkTSpace frame as a renderer rebuilds it: T and N
//   interpolated and not normalised, B = sign * cross(N, T);
// - the stored value c = normalize([T B N]^-1 n), so that the renderer's
//   normalize(c.x T + c.y B + c.z N) gives back n.
// Texels no triangle covers are then filled by `padding` rings of dilation
// (each ring: the mean of its covered 8-neighbours), so mip levels do not
// bleed background into the islands; beyond that the map is flat (0, 0, 1).
// The atlas's own seams are where the islands end: a texel belongs to one
// triangle, and the padding repeats the island's border outward.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/TangentFramesValue.h"
#include "mesh/MikkTSpace.h"

namespace skg {

struct TangentSpaceBakeOptions {
  int width = 0, height = 0;  // 0: the detail map's size
  int padding = 16;           // dilation rings, in texels (at least 8 for mipmapping)
};

struct TangentSpaceBakeResult {
  cv::Mat normals;   // CV_32FC3 unit MikkTSpace tangent-space normals, row 0 at the top
  cv::Mat coverage;  // CV_8UC1: 255 where a triangle covers the texel, 128 in the padding, 0 elsewhere
};

// `mesh` carries one MikkTSpace tangent per vertex (withMikkTSpaceTangents);
// paperFrames are the paper basis's frames of its source mesh, indexed by
// mesh.sourceVertex. Throws std::invalid_argument on inconsistent inputs.
TangentSpaceBakeResult bakeTangentSpaceNormals(const TangentMesh& mesh, const TangentFramesData& paperFrames,
                                               const cv::Mat& textureSpaceNormals, const TangentSpaceBakeOptions& options);

// The same map one tile at a time (an editor's edit recomputes only the
// tiles whose detail changed; TangentSpaceBakeNode.cpp). The output is the
// detail map's size. A tile's texels depend on the detail map and the
// triangles within bakeTileHalo() texels of it (the bilinear sample and the
// padding's rings), so it is baked in that window, with the window's
// triangles in index order (the whole map's order), and cut out: the same
// texels, to the bit, as the whole map's (tested).
int bakeTileHalo(const TangentSpaceBakeOptions& options);
// Per tile of a `tile`-square grid over `map`, the triangles whose texels lie
// within `halo` of it, in index order.
std::vector<std::vector<std::uint32_t>> trianglesByTile(const TangentMesh& mesh, cv::Size map, int tile, int halo);
TangentSpaceBakeResult bakeTangentSpaceTile(const TangentMesh& mesh, const TangentFramesData& paperFrames, const cv::Mat& textureSpaceNormals,
                                            const TangentSpaceBakeOptions& options, cv::Rect tile, const std::vector<std::uint32_t>& triangles);

// The dilation step on its own: `rings` rings of coverage grown outward on
// CV_32FC3 unit normals (coverage 0 = empty; grown texels get 128).
void dilateNormals(cv::Mat& normals, cv::Mat& coverage, int rings);

}  // namespace skg
