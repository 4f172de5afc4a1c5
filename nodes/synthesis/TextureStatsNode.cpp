#include "TextureStatsNode.h"

#include "TextureMetrics.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/GraphFile.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeTextureStatsNode() {
  NodeTypeInfo t;
  t.name = "TextureStats";
  t.category = "Synthesis";
  t.doc = "Measures a grown normal map against its exemplar: histogram L1, power spectrum, pores, coverage, repetition.";
  t.sink = true;
  t.inputs = {
      {"exemplar", {ValueType::NormalMap}, true, false, "the exemplar"},
      {"texture", {ValueType::NormalMap}, true, false, "the grown map"},
  };
  t.params = {ParamSpec::file("path", "", FileRole::Write, "optional JSON file for the figures (they always go to the cook report)")};
  t.params.back().optionalPath = true;
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto ex = ctx.input<NormalMapValue>("exemplar");
    const auto tex = ctx.input<NormalMapValue>("texture");
    const TextureReport r = measureTexture(ex->normals(), tex->normals());
    const nlohmann::json doc = {{"hist_l1", r.histL1},
                                {"psd", r.psd},
                                {"pore_density_exemplar", r.poreDensityExemplar},
                                {"pore_density_texture", r.poreDensityOutput},
                                {"pore_density_ratio", r.poreDensityRatio()},
                                {"coverage", r.coverage},
                                {"repetition", r.repetition}};
    ctx.setReport(doc);
    if (const std::string& path = ctx.params().getString("path"); !path.empty()) {
      const auto out = ctx.resolveOutputPath(path);
      writeFileAtomically(out, doc.dump(2) + "\n", {FileKind::Json});
      ctx.recordFileWritten(out);
    }
  });
  return t;
}

}  // namespace skg
