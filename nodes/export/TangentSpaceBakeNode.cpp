#include "TangentSpaceBakeNode.h"

#include "TangentSpaceBake.h"
#include "common/PartialValue.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/CostLimits.h"
#include "graph_runtime/TileGrid.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "nodes/common/Parallel.h"

namespace skg {
namespace {

constexpr int kVersion = 1;

// Incremental in space (docs/architecture.md): when the detail map carries
// tile keys (CurveSpline's output does) and partial results are kept, each
// output tile is a partial result keyed by the mesh, the frames, the
// options and the keys of the detail tiles within the bake's halo; after an
// edit only tiles whose neighbourhood changed are baked again.
struct TiledBake {
  cv::Mat normals, coverage;
  std::vector<Hash128> keys;
  int computed = 0;
};

TiledBake bakeByTiles(const ComputeContext& ctx, const TangentMesh& mesh, const TangentFramesData& frames, const NormalMapValue& detail,
                      const TangentSpaceBakeOptions& o) {
  const cv::Size map = detail.normals().size();
  const TileGrid grid{map, detail.tileSize()};
  const int halo = bakeTileHalo(o) + 1;  // + 1: the bilinear sample's neighbour
  const std::vector<std::vector<std::uint32_t>> bins = trianglesByTile(mesh, map, grid.tile, halo);
  TiledBake r;
  r.normals.create(map, CV_32FC3);
  r.coverage.create(map, CV_8UC1);
  r.keys.resize(bins.size());
  // What every tile depends on besides its detail: the mesh, the frames and the options.
  Hasher common;
  common.append(std::string_view("TangentSpaceBake tile"));
  common.append(static_cast<std::int64_t>(kVersion));
  common.append(ctx.inputHash("mesh"));
  common.append(ctx.inputHash("frames"));
  for (std::int64_t v : {std::int64_t(o.padding), std::int64_t(map.width), std::int64_t(map.height), std::int64_t(grid.tile)}) common.append(v);
  const Hash128 base = common.finish();
  // Every tile's key, and what the cache holds already.
  std::vector<std::shared_ptr<const PartialValue<TangentSpaceBakeResult>>> found(bins.size());
  int missing = 0;
  for (int t = 0; t < grid.count(); ++t) {
    Hasher h;
    h.append(base);
    h.append(static_cast<std::int64_t>(t));
    const cv::Rect cells = grid.cellsNear(grid.rect(t), halo);
    for (int y = cells.y; y < cells.y + cells.height; ++y)
      for (int x = cells.x; x < cells.x + cells.width; ++x) h.append(detail.tileKeys()[grid.index(x, y)]);
    r.keys[static_cast<std::size_t>(t)] = h.finish();
    found[static_cast<std::size_t>(t)] = std::dynamic_pointer_cast<const PartialValue<TangentSpaceBakeResult>>(ctx.findPartial(r.keys[static_cast<std::size_t>(t)]));
    missing += !found[static_cast<std::size_t>(t)];
  }
  // Over half the tiles missing (a first bake, or an edit that reaches most
  // of the map): bake the map in one piece and keep its tiles (the same
  // texels as the tiles'). Below that the tiles' windows cost less than the
  // one-piece bake's full-size buffers, which in an editor holding gigabytes
  // of results are fresh memory (bench_face, CurveSplineAfterOneRegionEdit:
  // 245 tiles by window 0.52 s, 441 in one piece 0.9-1.0 s).
  TangentSpaceBakeResult whole;
  if (missing * 2 > static_cast<int>(bins.size())) whole = bakeTangentSpaceNormals(mesh, frames, detail.normals(), o);
  skg::parallelFor(cv::Range(0, static_cast<int>(bins.size())), [&](const cv::Range& range) {
    for (int t = range.start; t < range.end; ++t) {
      const cv::Rect rect = grid.rect(t);
      auto tileValue = found[static_cast<std::size_t>(t)];
      if (!tileValue) {
        TangentSpaceBakeResult b = whole.normals.empty()
                                       ? bakeTangentSpaceTile(mesh, frames, detail.normals(), o, rect, bins[static_cast<std::size_t>(t)])
                                       : TangentSpaceBakeResult{whole.normals(rect).clone(), whole.coverage(rect).clone()};
        const std::size_t bytes = b.normals.total() * b.normals.elemSize() + b.coverage.total();
        tileValue = std::make_shared<PartialValue<TangentSpaceBakeResult>>(std::move(b), bytes);
        ctx.storePartial(r.keys[static_cast<std::size_t>(t)], tileValue);
      }
      tileValue->data().normals.copyTo(r.normals(rect));
      tileValue->data().coverage.copyTo(r.coverage(rect));
    }
  });
  r.computed = missing;
  return r;
}

}  // namespace

NodeTypeInfo makeTangentSpaceBakeNode() {
  NodeTypeInfo t;
  t.name = "TangentSpaceBake";
  t.category = "Export";
  t.version = kVersion;
  t.doc = "Re-expresses a texture-space detail map as the mesh's MikkTSpace tangent-space normal map (Blender, Unreal, Unity, "
          "Marmoset, glTF), with edge padding; shaded with TangentBake's mikktspace basis it looks as the paper basis shows "
          "the detail map.";
  t.inputs = {
      {"mesh", {ValueType::Mesh}, true, false, "the mesh whose UV atlas the map is for"},
      {"frames", {ValueType::TangentFrames}, true, false, "the paper (or standard) frames the detail map is shaded with"},
      {"normals", {ValueType::NormalMap}, true, false, "the texture-space detail map (a grown or assembled face map)"},
  };
  t.outputs = {{"normals", ValueType::NormalMap, "MikkTSpace tangent-space normals; mask = texels the triangles cover"}};
  t.params = {
      ParamSpec::integer("width", 0, 0, 65536, "output width in texels (0: the detail map's)").asResolution(),
      ParamSpec::integer("height", 0, 0, 65536, "output height in texels (0: the detail map's)").asResolution(),
      ParamSpec::integer("padding", 16, 0, 256, "texels of edge padding grown around each UV island (8 or more for mipmaps)"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto mesh = ctx.input<MeshValue>("mesh");
    const auto frames = ctx.input<TangentFramesValue>("frames");
    const auto detail = ctx.input<NormalMapValue>("normals");
    if (detail->space() != NormalSpace::Texture)
      throw std::runtime_error(std::string("input 'normals' is already a ") + normalSpaceName(detail->space()) +
                               " map; TangentSpaceBake converts texture-space maps");
    if (frames->frames().basis == "mikktspace")
      throw std::runtime_error("input 'frames' is MikkTSpace; connect the paper (or standard) frames the detail map is shaded with");
    if (frames->frames().dU.size() != mesh->mesh().positions.size())
      throw std::runtime_error("input 'frames' has " + std::to_string(frames->frames().dU.size()) + " vertices, the mesh " +
                               std::to_string(mesh->mesh().positions.size()) + ": bake the frames from this mesh");
    const ParamSet& p = ctx.params();
    TangentSpaceBakeOptions o;
    o.width = static_cast<int>(p.getInt("width"));
    o.height = static_cast<int>(p.getInt("height"));
    o.padding = static_cast<int>(p.getInt("padding"));
    const double w = o.width ? o.width : detail->normals().cols, h = o.height ? o.height : detail->normals().rows;
    // The map, its coverage and one coverage copy for the padding.
    ctx.checkCost({w * h * o.padding * 4e-9, w * h * 14.0, "TangentSpaceBake at " + sizeText(w, h), "lower width and height"});
    const TangentMesh tangentMesh = withMikkTSpaceTangents(mesh->mesh());
    const bool sameSize = (o.width == 0 || o.width == detail->normals().cols) && (o.height == 0 || o.height == detail->normals().rows);
    cv::Mat normals, coverage;
    std::vector<Hash128> tileKeys;
    if (ctx.keepsPartials() && detail->tileSize() > 0 && sameSize) {
      TiledBake r = bakeByTiles(ctx, tangentMesh, frames->frames(), *detail, o);
      ctx.setReport({{"tiles_computed", r.computed}, {"tiles", static_cast<int>(r.keys.size())}});
      normals = std::move(r.normals), coverage = std::move(r.coverage), tileKeys = std::move(r.keys);
    } else {
      TangentSpaceBakeResult r = bakeTangentSpaceNormals(tangentMesh, frames->frames(), detail->normals(), o);
      normals = std::move(r.normals), coverage = std::move(r.coverage);
    }
    cv::Mat islands = coverage == 255;
    auto out = std::make_shared<NormalMapValue>(std::move(normals), std::move(islands), NormalSpace::Tangent);
    if (!tileKeys.empty()) out->setTileKeys(detail->tileSize(), std::move(tileKeys));
    ctx.setOutput("normals", std::move(out));
  });
  return t;
}

}  // namespace skg
