#include "LafortuneViewNode.h"

#include "RenderSession.h"
#include "graph_runtime/ComputeContext.h"

namespace skg {

PreviewSettings previewSettingsFromParams(const ParamSet& p) {
  PreviewSettings s;
  s.width = static_cast<int>(p.getInt("width"));
  s.height = static_cast<int>(p.getInt("height"));
  s.samples = static_cast<int>(p.getInt("samples"));
  s.specular = p.getString("specular") == "vertex" ? SpecularMode::Vertex : SpecularMode::Pixel;
  s.fineStructure = p.getBool("fine_structure");
  s.diffuseScale = static_cast<float>(p.getFloat("diffuse_scale"));
  s.scattering = p.getBool("scattering");
  s.softenDiffuse = p.getBool("soften_diffuse");
  s.meshUnitMm = static_cast<float>(p.getFloat("mesh_unit_mm"));
  s.specularAntialiasing = p.getBool("specular_antialiasing");
  for (int i = 0; i < 3; ++i) {
    const std::string k = "lobe" + std::to_string(i);
    s.brdf.lobes[i] = {glm::vec3(p.getVec3(k + "_cxy")), glm::vec3(p.getVec3(k + "_cz")), glm::vec3(p.getVec3(k + "_n"))};
  }
  s.lights.clear();
  for (int i = 1; i <= 2; ++i) {
    const std::string k = "light" + std::to_string(i);
    if (p.getFloat(k + "_intensity") <= 0) continue;
    PreviewLight l;
    l.directional = p.getString(k + "_type") == "directional";
    l.position = glm::vec3(p.getVec3(k + "_position"));
    l.color = glm::vec3(glm::dvec3(p.getColor(k + "_color")));
    l.intensity = static_cast<float>(p.getFloat(k + "_intensity"));
    s.lights.push_back(l);
  }
  s.camera = {static_cast<float>(p.getFloat("azimuth_deg")), static_cast<float>(p.getFloat("elevation_deg")),
              static_cast<float>(p.getFloat("distance")), static_cast<float>(p.getFloat("fov_deg")),
              static_cast<float>(p.getFloat("target_height"))};
  s.exposure = static_cast<float>(p.getFloat("exposure"));
  s.toneMap = p.getBool("tone_map");
  return s;
}

NodeTypeInfo makeLafortuneViewNode() {
  const LafortuneBrdf skin = LafortuneBrdf::measuredSkin();
  NodeTypeInfo t;
  t.name = "LafortuneView";
  t.category = "Render";
  t.farmJob = true;
  t.version = 4;  // 2: specular anti-aliasing (the normal map's spread widens the lobes where it is minified); 3: its lobes take the spread-averaged cosine; 4: the mirror lobes take the lit normal's cosine and a spread narrowed across the view, the spread between blended texels counts (preview/PrefilteredLobes.h)
  t.doc = "Renders the mesh with texture-space bump mapping and the 3-lobe Lafortune skin BRDF (OpenGL, headless).";
  t.inputs = {
      {"mesh", {ValueType::Mesh}, true, false, "the head"},
      {"frames", {ValueType::TangentFrames}, true, false,
       "its frames (TangentBake): paper or standard for texture-space maps, mikktspace for tangent-space maps"},
      {"normals", {ValueType::NormalMap}, false, false, "the face normal map, in the mesh's UV space (flat when absent)"},
      {"albedo", {ValueType::Image}, false, false, "the albedo map, linear RGB(A) (white when absent)"},
  };
  t.outputs = {{"image", ValueType::Image, "the render: linear, tone mapped (SaveImage writes sRGB PNGs)"}};
  t.params = {
      ParamSpec::integer("width", 640, 16, 8192, "image width"),
      ParamSpec::integer("height", 480, 16, 8192, "image height"),
      ParamSpec::integer("samples", 4, 1, 16, "multisampling samples per pixel (1 = off)"),
      ParamSpec::choice("specular", "pixel", {"pixel", "vertex"},
                        "lobes on the per-pixel normal (pixel) or on vertex normals, as the paper's 2001 hardware had to"),
      ParamSpec::boolean("fine_structure", true, "use the normal map (off: flat normals, the paper's Figure 7 comparison)"),
      ParamSpec::real("diffuse_scale", 1.0, 0.0, 10.0, "multiplies the albedo's diffuse term"),
      ParamSpec::boolean("scattering", false,
                         "pre-integrated subsurface scattering (Penner 2011, d'Eon and Luebke's skin profile): softer, redder "
                         "shadow edges where the head curves (off: the paper's Lambertian diffuse, exactly)")
          .labelled("Subsurface scattering"),
      ParamSpec::boolean("soften_diffuse", true, "with scattering: the diffuse sees the normal map two mip levels coarser "
                                                 "(the pores stay sharp in the specular)")
          .shownWhen("scattering", {"true"}),
      ParamSpec::real("mesh_unit_mm", 1000.0, 0.001, 1e6, "with scattering: millimetres per mesh unit (the heads are in metres)")
          .labelled("Mesh unit (mm)")
          .shownWhen("scattering", {"true"}),
      ParamSpec::boolean("specular_antialiasing", true,
                         "Toksvig specular anti-aliasing: where the normal map is minified, the lobes widen by the spread of "
                         "the normals a pixel averages, so distant skin keeps the highlight its fine structure gives up close "
                         "(off: plain mip-mapped normals, sharper and shinier with distance)")
          .labelled("Specular anti-aliasing")
          .shownWhen("fine_structure", {"true"}),
  };
  for (int i = 0; i < 3; ++i) {
    const std::string k = "lobe" + std::to_string(i);
    const LafortuneLobe& l = skin.lobes[i];
    t.params.push_back(ParamSpec::vec3(k + "_cxy", glm::dvec3(l.cxy), "lobe " + std::to_string(i) + " C_xy per RGB channel (measured skin)"));
    t.params.push_back(ParamSpec::vec3(k + "_cz", glm::dvec3(l.cz), "lobe " + std::to_string(i) + " C_z per RGB channel"));
    t.params.push_back(ParamSpec::vec3(k + "_n", glm::dvec3(l.n), "lobe " + std::to_string(i) + " exponent n per RGB channel"));
  }
  for (int i = 1; i <= 2; ++i) {
    const std::string k = "light" + std::to_string(i);
    t.params.push_back(ParamSpec::choice(k + "_type", "point", {"point", "directional"}, "light " + std::to_string(i) + ": a point or a directional light"));
    t.params.push_back(ParamSpec::vec3(k + "_position", i == 1 ? glm::dvec3(0.35, 0.3, 0.6) : glm::dvec3(-0.5, 0.1, 0.3),
                                       "world position (point) or direction toward the light (directional); the head is ~0.2 units wide"));
    t.params.push_back(ParamSpec::color(k + "_color", {1, 1, 1, 1}, "light colour (linear)"));
    t.params.push_back(ParamSpec::real(k + "_intensity", i == 1 ? 1.0 : 0.0, 0.0, 1000.0, "irradiance scale (0 = off)"));
  }
  t.params.push_back(ParamSpec::real("azimuth_deg", 25.0, -360.0, 360.0, "orbit camera: azimuth around the head (0 = front)"));
  t.params.push_back(ParamSpec::real("elevation_deg", 5.0, -89.0, 89.0, "orbit camera: elevation"));
  t.params.push_back(ParamSpec::real("distance", 0.55, 0.01, 100.0, "orbit camera: distance from the mesh's centre"));
  t.params.push_back(ParamSpec::real("fov_deg", 35.0, 5.0, 120.0, "orbit camera: vertical field of view"));
  t.params.push_back(ParamSpec::real("target_height", 0.0, -100.0, 100.0,
                                     "orbit camera: the point it circles and looks at, this far above the mesh's centre (mesh units: a bust's head)"));
  t.params.push_back(ParamSpec::real("exposure", 2.5, 0.0, 100.0, "multiplies the radiance before tone mapping"));
  t.params.push_back(ParamSpec::boolean("tone_map", true, "filmic tone mapping (off: raw linear radiance)"));
  t.params.push_back(ParamSpec::choice("backend", "auto", {"auto", "egl", "osmesa"}, "headless OpenGL: EGL surfaceless or OSMesa"));
  // The inspector's headings, in the order above.
  for (ParamSpec& spec : t.params) {
    const std::string& n = spec.name;
    spec.group = n == "width" || n == "height" || n == "samples"                ? "Image"
                 : n == "specular" || n == "fine_structure" || n == "diffuse_scale" || n == "scattering" || n == "soften_diffuse" ||
                           n == "mesh_unit_mm" || n == "specular_antialiasing"
                     ? "Shading"
                 : n.rfind("lobe", 0) == 0                                          ? "BRDF lobes (measured skin)"
                 : n.rfind("light1", 0) == 0                                        ? "Light 1"
                 : n.rfind("light2", 0) == 0                                        ? "Light 2"
                 : n == "exposure" || n == "tone_map" || n == "backend"             ? "Output"
                                                                                    : "Camera";
  }
  for (const std::string light : {"light1", "light2"})
    for (ParamSpec& spec : t.params)
      if (spec.name == light + "_position") spec.label = "Position / direction";
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext& ctx) {
    const ParamSet& p = ctx.params();
    const PreviewSettings s = previewSettingsFromParams(p);
    // Multisampled colour and depth on the GL side, then the resolved image read back.
    const double pixels = double(s.width) * double(s.height);
    ctx.checkCost({0.0, pixels * (double(s.samples) * 20.0 + 12.0 * 3.0),
                   "LafortuneView at " + sizeText(s.width, s.height) + " with " + std::to_string(s.samples) + " samples",
                   "lower width, height or samples"});
    RenderSession::Inputs in{ctx.input<MeshValue>("mesh"), ctx.input<TangentFramesValue>("frames"),
                             ctx.optionalInput<NormalMapValue>("normals"), ctx.optionalInput<ImageValue>("albedo")};
    if (in.albedo && in.albedo->image().channels() < 3) throw std::runtime_error("input 'albedo' must be RGB or RGBA");
    const bool mikk = in.frames->frames().basis == "mikktspace";
    if (in.normals && mikk && in.normals->space() != NormalSpace::Tangent)
      throw std::runtime_error("input 'normals' is a texture-space map but the frames are MikkTSpace: use TangentBake's paper basis, "
                               "or convert the map with TangentSpaceBake");
    cv::Mat image = RenderSession::instance().render(in, s, glBackendFromName(p.getString("backend")));
    ctx.setOutput("image", std::make_shared<ImageValue>(std::move(image)));
  });
  return t;
}

}  // namespace skg
