#include "PhotometricStereoNode.h"

#include "PhotometricStereo.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makePhotometricStereoNode() {
  NodeTypeInfo t;
  t.name = "PhotometricStereo";
  t.category = "Capture";
  // 2: unsolved pixels filled from their neighbours, the confidence output.
  // 3: robust: the calibrated diffuse fall-off, unreliable normals regularised.
  t.version = 3;
  t.doc = "Per-pixel normals and albedo from photographs under known lights (least squares or robust).";
  t.inputs = {{"photos", {ValueType::PhotoSet}, true, false, "the photographs and their lights"}};
  t.outputs = {
      {"normals", ValueType::NormalMap,
       "unit normals over the photo set's mask; pixels that could not be solved (fewer than 3 usable samples) are "
       "filled from their neighbours and have confidence 0"},
      {"albedo", ValueType::Image, "albedo, RGB when the photographs are RGB"},
      {"residual", ValueType::Image, "RMS error of the Lambertian fit per pixel"},
      {"confidence", ValueType::Image,
       "per pixel: 1 / (1 + (residual / (0.05 albedo))^2) where solved (0.5 at a 5 % residual; robust: the residual "
       "corrected for the samples used, 0.5 for a fit of exactly three), 0 where filled from the neighbours or outside "
       "the mask; robust normals below 0.5 are regularised towards their neighbours"},
  };
  t.params = {
      ParamSpec::choice("method", "least_squares", {"least_squares", "robust"},
                        "least_squares: the paper's solve over every light; robust: leaves out shadowed, saturated and "
                        "specular samples per pixel (captures without polarizers) and fits the diffuse fall-off"),
      ParamSpec::real("falloff_exponent", 0.0, 0.0, 2.0,
                      "robust: the diffuse fall-off I = albedo (n.l)^exponent; 0 calibrates it from the photographs "
                      "(1 to 1.4), 1 is Lambert's law"),
      ParamSpec::boolean("regularize", true,
                         "robust: blend normals of confidence below 0.5 (residual above 5 % of the albedo) with their "
                         "neighbours; reliable pixels are never changed"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const auto photos = ctx.input<PhotoSetValue>("photos");
    RobustOptions robust;
    robust.falloffExponent = ctx.params().getFloat("falloff_exponent");
    robust.regularizeUnreliable = ctx.params().getBool("regularize");
    const PhotometricResult r =
        ctx.params().getString("method") == "robust" ? solveRobust(*photos, robust) : solveLeastSquares(*photos);
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(r.normals, r.mask));
    ctx.setOutput("albedo", std::make_shared<ImageValue>(r.albedo));
    ctx.setOutput("residual", std::make_shared<ImageValue>(r.residual));
    ctx.setOutput("confidence", std::make_shared<ImageValue>(r.confidence));
  });
  return t;
}

}  // namespace skg
