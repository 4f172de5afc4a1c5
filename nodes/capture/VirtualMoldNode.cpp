#include "VirtualMoldNode.h"

#include "LightRig.h"
#include "VirtualMold.h"
#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg {

NodeTypeInfo makeVirtualMoldNode() {
  NodeTypeInfo t;
  t.name = "VirtualMold";
  t.category = "Capture";
  t.doc = "A procedural skin mold (furrows, cells, pores, wrinkles) photographed on the turntable, with ground truth.";
  t.outputs = {
      {"photos", ValueType::PhotoSet, "the turntable photographs"},
      {"normals", ValueType::NormalMap, "ground-truth normals of the mold (curvature included)"},
      {"height", ValueType::Image, "the height field, in pixels"},
  };
  t.params = {
      ParamSpec::choice("region", "cheek", skinRegionNames(),
                        "skin character: forehead (horizontal furrows, fine cells), nose (large dense pores), cheek (fine cells, sparse pores), chin"),
      ParamSpec::integer("size", 256, 16, 4096, "side of the mold image, pixels"),
      ParamSpec::real("scale", 1.0, 0.25, 4.0, "multiplies every feature size (pores, cells, furrows)"),
      ParamSpec::integer("seed", 1, 0, 1000000000, "random seed: the same seed gives the same mold"),
      ParamSpec::real("curvature_deg", 12.0, 0.0, 60.0, "tilt of the curved mold at its edge (0 = flat); Flatten removes it"),
      ParamSpec::integer("lights", 8, 3, 64, "turntable lights, evenly spaced in azimuth"),
      ParamSpec::real("elevation_deg", 45.0, 5.0, 89.0, "light elevation above the mold's plane"),
      ParamSpec::real("specular", 0.0, 0.0, 1.0, "Blinn-Phong highlight strength (a mold shot without polarizers)"),
      ParamSpec::boolean("cast_shadows", false, "shadow the furrows and pores the light cannot reach"),
      ParamSpec::real("noise", 0.0, 0.0, 0.2, "sensor noise, Gaussian sigma (1 = white)"),
      ParamSpec::choice("bit_depth", "float", {"float", "16", "8"}, "quantise the photographs like an 8 or 16-bit camera"),
  };
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    MoldOptions mo;
    mo.region = skinRegionFromName(p.getString("region"));
    mo.size = static_cast<int>(p.getInt("size"));
    mo.scale = p.getFloat("scale");
    mo.seed = static_cast<std::uint64_t>(p.getInt("seed"));
    mo.curvatureDeg = p.getFloat("curvature_deg");
    const cv::Mat height = moldHeight(mo);
    ctx.checkCancelled();
    const cv::Mat normals = normalsFromHeight(height);
    TurntableRig rig;
    rig.count = static_cast<int>(p.getInt("lights"));
    rig.elevationDeg = p.getFloat("elevation_deg");
    MoldLighting ml;
    ml.directions = turntableDirections(rig);
    ml.specular = p.getFloat("specular");
    ml.castShadows = p.getBool("cast_shadows");
    ml.noise = p.getFloat("noise");
    const std::string bits = p.getString("bit_depth");
    ml.bits = bits == "8" ? 8 : bits == "16" ? 16 : 0;
    ml.seed = mo.seed;
    std::vector<cv::Mat> photos = photographMold(height, normals, ml);
    std::vector<PhotoLight> lights;
    for (std::size_t i = 0; i < ml.directions.size(); ++i) {
      PhotoLight l;
      l.direction = ml.directions[i];
      l.source = "VirtualMold light " + std::to_string(i);
      lights.push_back(l);
    }
    ctx.setOutput("photos", std::make_shared<PhotoSetValue>(std::move(photos), std::move(lights)));
    ctx.setOutput("normals", std::make_shared<NormalMapValue>(normals));
    ctx.setOutput("height", std::make_shared<ImageValue>(height));
  });
  return t;
}

}  // namespace skg
