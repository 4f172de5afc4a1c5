#pragma once
// Pictures of port values for the editor: thumbnails on nodes and the 2D
// viewer. Images are linear in memory and shown sRGB-encoded; normal maps
// encoded (n * 0.5 + 0.5) or as shaded relief; label maps in region colours.

#include <QImage>
#include <QPointF>
#include <QString>

#include "graph_runtime/NodeType.h"
#include "graph_runtime/Value.h"

namespace skg {

enum class DisplayChannel { RGB, R, G, B, A };
enum class NormalDisplay { Encoded, Relief };

struct DisplayOptions {
  DisplayChannel channel = DisplayChannel::RGB;
  NormalDisplay normals = NormalDisplay::Encoded;
  int maxSide = 0;  // > 0: downsampled (area filter) so the longer side is at most this
};

// A null QImage when the value has no picture (meshes, frames, reports).
QImage displayImage(const Value& value, const DisplayOptions& options = {});
struct MeshData;
struct TangentFramesData;
// The mesh's UV layout with its frames (TangentBake's outputs), a glyph per
// cell of a 32 x 32 grid at its vertex nearest the centre: a red line along +u for dU, and a line for dV at
// dV's angle from dU in the tangent plane, as long as |dV| / |dU| (clamped to
// 1/4..2), green where the frame is right-handed (N.(dU x dV) > 0), magenta
// where it is mirrored. A square, orthonormal frame is a red and a green line
// at right angles; skew, stretch and mirrored islands show at a glance.
// Empty when the frames do not match the mesh's vertices.
QImage framesPicture(const MeshData& mesh, const TangentFramesData& frames, int side);
// One line: type and size ("NormalMap 4096 x 2048", "Mesh: 12928 vertices, 25600 triangles").
QString describeValue(const Value& value);
// The value under a point of its picture, as stored (float32, linear), not
// the display bytes: "(x, y)" in the value's own pixels, then for a normal
// map "n (x, y, z)" with its tilt from +Z and azimuth in degrees, for an
// image its channels (a photo set: its first photograph's), for a label map
// the label. `at` is in [0, 1)^2 of the picture; empty outside or for
// values without pixels.
QString describePixel(const Value& value, QPointF at);
// Which output of a node type its thumbnail shows: the first with a picture
// (Image, NormalMap, LabelMap, PhotoSet), or -1 for none, for sinks and for
// renders (those live in the 3D preview).
int thumbnailOutput(const NodeTypeInfo& type);
// A distinct colour per region label (labels < 0: dark grey).
QRgb regionColor(int label);

}  // namespace skg
