#pragma once
// The paper's real-time rendering, made modern: per-pixel bump mapping in
// texture space with the measured Lafortune skin BRDF. Shared by the
// editor's QOpenGLWidget and headless renders; it draws with whatever GL 3.3
// core context is current and links no GL library (GLFunctions.h).
//
// Per vertex (object space): the light position is brought into object
// space with the inverse object-to-world matrix (on the CPU, once a frame),
// light and view vectors are formed and interpolated with the vertex's frame.
// Per pixel, the map's normal t is taken through the interpolated frame,
// n = normalize(t.x dU + t.y dV + t.z N_uv) (the paper's M_T = [dU dV N_uv];
// for MikkTSpace frames dV is sign * cross(N, T) rebuilt per pixel), and lit
// in object space. (The paper moved L and V into texture space instead,
// L' = M_T^T L renormalised per pixel: the same for orthonormal frames, but
// the paper frames of a real head are up to tens of degrees off orthogonal,
// where that renormalisation distorts shading and no baked tangent-space map
// can reproduce it.) Diffuse: albedo / pi x n.L. Specular: the 3-lobe
// Lafortune BRDF on the vertex normal (`Vertex`, the paper's 2001 limit) or
// on the per-pixel normal (`Pixel`, read from a table of the lobes rebuilt
// when the BRDF changes: LobeTable.h). One program per shading mode and
// basis (branches on uniforms are not free on llvmpipe).
//
// Textures and vertex buffers are uploaded by setMesh / setNormalMap /
// setAlbedo only: a BRDF, light or camera change re-renders without
// re-uploading anything. Image-based lighting (EnvironmentPass.h) adds the
// environment's diffuse and per-lobe specular to the lights when it is on.

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "ClusterCulling.h"
#include "EnvironmentPass.h"
#include "GLFunctions.h"
#include "Lafortune.h"
#include "PrefilteredLobes.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/TangentFramesValue.h"

namespace skg {

struct PreviewLight {
  glm::vec3 position{0.6f, 0.5f, 1.0f};  // world; a direction toward the light when directional
  bool directional = false;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
};

struct OrbitCamera {
  float azimuthDeg = 25.0f, elevationDeg = 5.0f;
  float distance = 0.55f;  // from the mesh's bounding-box centre, in mesh units
  float fovDeg = 35.0f;
  float targetHeight = 0.0f;  // the point orbited and looked at: this far above the bounding box's centre
};

enum class SpecularMode { Vertex, Pixel };
enum class PreviewOutput {
  Linear,   // RGBA16F: radiance x exposure, tone mapped unless toneMap is off (the node's Image)
  Display,  // RGBA8: tone mapped and sRGB-encoded in the shader (a screen)
};

struct PreviewSettings {
  LafortuneBrdf brdf = LafortuneBrdf::measuredSkin();
  float diffuseScale = 1.0f;
  std::vector<PreviewLight> lights{PreviewLight{}};  // up to 4
  OrbitCamera camera;
  SpecularMode specular = SpecularMode::Pixel;
  bool fineStructure = true;
  bool toneMap = true;
  float exposure = 2.5f;
  int width = 640, height = 480;
  int samples = 4;  // multisampling (1 = off)
  glm::vec3 background{0.02f};
  PreviewOutput output = PreviewOutput::Linear;
  // Texture-coordinate scales: a map smaller than the face map tiled over the head (the editor's map preview).
  glm::vec2 normalMapRepeat{1.0f}, albedoRepeat{1.0f};
  // Image-based lighting, added to the lights (used once setEnvironment has been called).
  EnvironmentSettings environment;
  // Pre-integrated subsurface scattering (SkinScattering.h): the lights'
  // diffuse read from a table over N·L and the mesh's curvature, found per
  // pixel from how fast the interpolated normal turns; off, the paper's
  // Lambertian diffuse exactly. meshUnitMm: millimetres per mesh unit (the
  // heads are in metres). softenDiffuse: the diffuse also takes the normal
  // map `softenLevels` mip levels coarser (light diffused under the surface
  // does not see the finest pores), the specular keeps full detail.
  bool scattering = false;
  float meshUnitMm = 1000.0f;
  bool softenDiffuse = true;
  float softenLevels = 2.0f;
  // Specular anti-aliasing (Toksvig 2005; NormalVariance.h, LobeTable.h):
  // where the normal map is minified, each pixel-shaded lobe widens by the
  // spread of the normals its footprint averages, so that distant skin keeps
  // the broader, dimmer highlight its fine structure gives up close instead
  // of turning sharp and shiny; the diffuse takes the normals' mean length
  // and spread too. With fine structure; the lobes' part with Pixel specular.
  bool specularAntialiasing = true;
};

class PreviewRenderer {
public:
  // A GL 3.3 core context must be current; getProc resolves its entry points.
  explicit PreviewRenderer(const gl::ProcLoader& getProc);
  ~PreviewRenderer();
  PreviewRenderer(const PreviewRenderer&) = delete;
  PreviewRenderer& operator=(const PreviewRenderer&) = delete;

  // Frames of basis "mikktspace" (TangentBake) shade the normal map as a
  // MikkTSpace tangent-space map; any other basis, as the paper's texture space.
  void setMesh(const MeshData& mesh, const TangentFramesData& frames);
  // Unit normals (CV_32FC3), row 0 at the top; mipmapped, trilinear + anisotropic.
  void setNormalMap(const cv::Mat& normals);
  // Linear RGB(A) float, row 0 at the top.
  void setAlbedo(const cv::Mat& albedo);
  // The environment for image-based lighting (prefilterEnvironment's result, made off the GL thread).
  void setEnvironment(const PrefilteredEnvironment& environment);
  bool hasEnvironment() const { return environment_.ready(); }
  // How often the lobes' directional-albedo table was built (once, then per BRDF edit with the environment on).
  int lobeAlbedoBuilds() const { return environment_.lobeAlbedoBuilds(); }

  // Renders into the renderer's own (multisampled) framebuffer and reads it
  // back: CV_32FC3 linear, row 0 at the top.
  cv::Mat render(const PreviewSettings& settings);
  // The same frame without the read-back, finished (glFinish): what an
  // interactive frame costs, for benchmarks.
  void renderFrame(const PreviewSettings& settings);
  // Draws into the framebuffer bound by the caller (Qt's), at its viewport.
  void draw(const PreviewSettings& settings);

  int uploads() const { return uploads_; }  // mesh, normal-map and albedo uploads so far
  // How often the pixel lobes' table (LobeTable.h: 1 MiB, and 16 MiB with its variance layers) was built: once,
  // then on each BRDF edit; light, camera and other edits reuse it.
  int lobeTableBuilds() const { return lobeTableBuilds_; }
  // Anisotropic filtering of the normal map (1 = trilinear only, the default:
  // on llvmpipe each extra tap costs a trilinear fetch). Applies to the next setNormalMap.
  void setAnisotropy(int level) { anisotropyLevel_ = level; }
  // Clusters of triangles that face away are not submitted (ClusterCulling.h; on by default).
  void setClusterCulling(bool on) { clusterCulling_ = on; }
  int trianglesSubmitted() const { return trianglesSubmitted_; }  // by the last draw
  glm::mat4 viewProjection(const PreviewSettings& s) const;
  glm::vec3 cameraPosition(const PreviewSettings& s) const;

private:
  struct Program;
  Program& program(const PreviewSettings& s);
  void ensureTarget(const PreviewSettings& s);
  // RGBA8 rows already bottom-up, level 0 then normalMipLevels' levels.
  void uploadNormalMipmaps(unsigned texture, const cv::Mat& level0, const std::vector<cv::Mat>& levels);
  static bool toksvigOn(const PreviewSettings& s) { return s.specularAntialiasing && s.fineStructure; }
  void updateLobeTable(const LafortuneBrdf& brdf, bool layered);
  // Binds a float lookup table made once a process (`table` builds it and
  // gives its size) on texture unit `unit` for `sampler`, uploading it at its
  // first use; `unit` stays active.
  void bindLookupTable(unsigned& texture, int unit, int sampler, const std::function<const float*(int& width, int& height)>& table);
  bool environmentOn(const PreviewSettings& s) const { return s.environment.enabled && environment_.ready(); }

  gl::Functions gl_;
  EnvironmentPass environment_{gl_};
  std::array<std::unique_ptr<Program>, 1024> programs_;  // toksvig x soften x scattering x environment x basis x lights x specular x fine x output
  unsigned scatteringTex_ = 0;  // SkinScattering.h's table, uploaded at the first frame that scatters
  bool mikkTSpace_ = false;  // the mesh's frames are MikkTSpace (BASIS_MIKKTSPACE), not texture-space
  unsigned vao_ = 0, buffers_[3] = {0, 0, 0};
  unsigned normalTex_ = 0, albedoTex_ = 0;
  unsigned spareNormalTex_ = 0;  // the map before the current one, at another size (setNormalMap)
  cv::Size normalSize_{1, 1}, spareNormalSize_{0, 0};
  int indexCount_ = 0;
  std::vector<TriangleCluster> clusters_;
  bool clusterCulling_ = true;
  int trianglesSubmitted_ = 0;
  glm::vec3 boundsMin_{0}, boundsMax_{0};
  unsigned fboMsaa_ = 0, fboResolve_ = 0, rbColorMsaa_ = 0, rbDepth_ = 0, rbColor_ = 0;
  int targetW_ = 0, targetH_ = 0, targetSamples_ = 0;
  PreviewOutput targetOutput_ = PreviewOutput::Linear;
  int uploads_ = 0;
  static constexpr int kLobeTableSize = 256;
  static constexpr int kScatteringTableWidth = 256, kScatteringTableHeight = 32;
  unsigned lobeTex_ = 0;          // the summed lobes (2D), for plain frames
  unsigned layeredLobeTex_ = 0;   // with specular anti-aliasing: the mirror lobes' layers (3D)
  unsigned otherLobeTex_ = 0;     // and the other lobes (2D; PrefilteredLobes.h)
  MirrorLobeShape mirrorLobeShape_;
  unsigned diffuseSpreadTex_ = 0;              // LobeTable.h's DiffuseSpreadTable, at the first frame that needs it
  static constexpr int kDiffuseSpreadSize = 256;
  LafortuneBrdf lobeTableBrdf_;
  bool plainLobeTableCurrent_ = false, layeredLobeTablesCurrent_ = false;  // built from lobeTableBrdf_
  int lobeTableBuilds_ = 0;
  bool anisotropy_ = false;
  int anisotropyLevel_ = 1;
};

}  // namespace skg
