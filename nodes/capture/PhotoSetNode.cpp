#include "PhotoSetNode.h"

#include "PhotoSetLoader.h"
#include "graph_runtime/ComputeContext.h"

namespace skg {

NodeTypeInfo makePhotoSetNode() {
  NodeTypeInfo t;
  t.name = "PhotoSet";
  t.category = "Capture";
  t.doc = "Photographs of a mold under known lights: lights.json, the DiLiGenT layout, or a turntable folder.";
  t.outputs = {{"photos", ValueType::PhotoSet, "float32 linear photographs divided by their light's intensity, with lights and mask"}};
  t.params = {
      ParamSpec::file("path", "", FileRole::ReadFolder,
                      "a folder (lights.json, DiLiGenT files, or images in name order for the turntable) or a lights.json file"),
      ParamSpec::choice("channels", "gray", {"gray", "rgb"}, "gray (BT.601 luma, as DiLiGenT's baseline) or rgb (albedo per channel)"),
      ParamSpec::choice("color_space", "auto", {"auto", "linear", "srgb"},
                        "how pixel values are encoded: auto uses lights.json's color_space, linear for DiLiGenT, else sRGB for integer files"),
      ParamSpec::file("ambient", "", FileRole::Read, "optional dark frame (all lights off), subtracted from every photograph"),
      ParamSpec::integer("count", 8, 3, 360, "turntable: number of lights, evenly spaced in azimuth"),
      ParamSpec::real("elevation_deg", 45.0, 5.0, 89.0, "turntable: light elevation above the mold's plane"),
      ParamSpec::real("start_azimuth_deg", 0.0, -360.0, 360.0, "turntable: azimuth of the first image's light (0 = from the right)"),
      ParamSpec::boolean("clockwise", false, "turntable: lights advance clockwise as seen from the camera"),
      ParamSpec::file("chrome_sphere", "", FileRole::ReadFolder,
                      "optional folder of mirror-ball images under the same lights, in the same order: calibrates the directions"),
  };
  for (auto& p : t.params)
    if (p.name == "ambient" || p.name == "chrome_sphere") p.optionalPath = true;
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    PhotoSetOptions o;
    o.rgb = p.getString("channels") == "rgb";
    o.colorSpace = p.getString("color_space");
    if (!p.getString("ambient").empty()) o.ambient = ctx.resolveInputPath(p.getString("ambient"));
    if (!p.getString("chrome_sphere").empty()) o.chromeSphere = ctx.resolveInputPath(p.getString("chrome_sphere"));
    o.turntable.count = static_cast<int>(p.getInt("count"));
    o.turntable.elevationDeg = p.getFloat("elevation_deg");
    o.turntable.startAzimuthDeg = p.getFloat("start_azimuth_deg");
    o.turntable.clockwise = p.getBool("clockwise");
    ctx.setOutput("photos", loadPhotoSet(ctx.resolveInputPath(p.getString("path")), o));
  });
  return t;
}

}  // namespace skg
