#include "PreviewRenderer.h"

#include "SkinScattering.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <opencv2/imgproc.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "LobeTable.h"
#include "NormalVariance.h"
#include "nodes/common/Parallel.h"
#include "PreviewShaders.h"

namespace skg {
namespace {

constexpr GLenum kMaxAnisotropy = 0x84FE;  // GL_TEXTURE_MAX_ANISOTROPY(_EXT)

// Interleaved vertex: position, normal, uv, dU, dV, N_uv.
struct Vertex {
  glm::vec3 position, normal;
  glm::vec2 uv;
  glm::vec3 du, dv, nuv;
};

// Images are stored row 0 at the top; GL's t = 0 is the first row uploaded and
// our v = 0 is the bottom of the image: upload bottom row first.
cv::Mat flipForUpload(const cv::Mat& m) {
  cv::Mat f;
  cv::flip(m, f, 0);
  return f;
}

}  // namespace

struct PreviewRenderer::Program {
  GLuint id = 0;
  GLint viewProj, model, cameraObj, lightObj, lightE, cxy, cz, n, normalMap, albedo, diffuseScale, exposure, toneMap, lobeTable, lobeTableScale, normalRepeat, albedoRepeat;
  GLint scattering, scatteringCoord, curvatureScale, softenLevels, lobeLayerCoord, diffuseSpread, diffuseSpreadCoord;
  GLint otherLobeTable, mirrorLobeShape;
};

PreviewRenderer::PreviewRenderer(const gl::ProcLoader& getProc) {
  gl_.load(getProc);
  GLint extensions = 0;
  gl_.GetIntegerv(GL_NUM_EXTENSIONS, &extensions);
  auto getStringi = reinterpret_cast<PFNGLGETSTRINGIPROC>(getProc("glGetStringi"));
  for (GLint i = 0; getStringi && i < extensions; ++i) {
    const std::string e = reinterpret_cast<const char*>(getStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (e == "GL_EXT_texture_filter_anisotropic" || e == "GL_ARB_texture_filter_anisotropic") anisotropy_ = true;
  }
  gl_.GenVertexArrays(1, &vao_);
  gl_.GenBuffers(2, buffers_);
  // A flat (0, 0, 1) normal map and a white albedo until real ones are set,
  // in half floats so that the flat normal is exact (8 bits would tilt it).
  // The flat normal's alpha, its spread (NormalVariance.h), is 0.
  const float flat[4] = {0.5f, 0.5f, 1.0f, 0.0f}, white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
  for (auto [tex, px] : {std::pair{&normalTex_, flat}, std::pair{&albedoTex_, white}}) {
    gl_.GenTextures(1, tex);
    gl_.BindTexture(GL_TEXTURE_2D, *tex);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, 1, 1, 0, GL_RGBA, GL_FLOAT, px);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  }
}

PreviewRenderer::~PreviewRenderer() {
  for (auto& p : programs_)
    if (p) gl_.DeleteProgram(p->id);
  gl_.DeleteBuffers(2, buffers_);
  gl_.DeleteVertexArrays(1, &vao_);
  gl_.DeleteTextures(1, &normalTex_);
  if (spareNormalTex_) gl_.DeleteTextures(1, &spareNormalTex_);
  gl_.DeleteTextures(1, &albedoTex_);
  if (lobeTex_) gl_.DeleteTextures(1, &lobeTex_);
  if (layeredLobeTex_) gl_.DeleteTextures(1, &layeredLobeTex_);
  if (otherLobeTex_) gl_.DeleteTextures(1, &otherLobeTex_);
  if (diffuseSpreadTex_) gl_.DeleteTextures(1, &diffuseSpreadTex_);
  if (scatteringTex_) gl_.DeleteTextures(1, &scatteringTex_);
  if (fboMsaa_) gl_.DeleteFramebuffers(1, &fboMsaa_);
  if (fboResolve_) gl_.DeleteFramebuffers(1, &fboResolve_);
  const GLuint rbs[3] = {rbColorMsaa_, rbDepth_, rbColor_};
  gl_.DeleteRenderbuffers(3, rbs);
}

void PreviewRenderer::setMesh(const MeshData& m, const TangentFramesData& f) {
  if (f.dU.size() != m.positions.size())
    throw std::runtime_error("the frames have " + std::to_string(f.dU.size()) + " vertices, the mesh " +
                             std::to_string(m.positions.size()) + ": bake them from this mesh");
  std::vector<Vertex> v(m.positions.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {m.positions[i], m.normals[i], m.uvs[i], f.dU[i], f.dV[i], f.normal[i]};
  mikkTSpace_ = f.basis == "mikktspace";
  const MeshBounds b = meshBounds(m.positions);
  boundsMin_ = b.min;
  boundsMax_ = b.max;
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, buffers_[0]);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), GL_STATIC_DRAW);
  const std::size_t offsets[6] = {offsetof(Vertex, position), offsetof(Vertex, normal), offsetof(Vertex, uv),
                                  offsetof(Vertex, du), offsetof(Vertex, dv), offsetof(Vertex, nuv)};
  for (GLuint a = 0; a < 6; ++a) {
    gl_.EnableVertexAttribArray(a);
    gl_.VertexAttribPointer(a, a == 2 ? 2 : 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsets[a]));
  }
  // Triangles in an order whose runs are compact patches, for culling them by cluster.
  const std::vector<glm::uvec3> ordered = spatiallyCoherentOrder(m.positions, m.triangles);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[1]);
  gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(ordered.size() * sizeof(glm::uvec3)), ordered.data(), GL_STATIC_DRAW);
  indexCount_ = static_cast<int>(ordered.size() * 3);
  clusters_ = buildTriangleClusters(m.positions, ordered);
  gl_.BindVertexArray(0);
  ++uploads_;
}

void PreviewRenderer::setNormalMap(const cv::Mat& normals) {
  if (normals.type() != CV_32FC3) throw std::runtime_error("the normal map must be float32 xyz");
  // (n + 1) / 2 as 8-bit RGBA: llvmpipe's fast texture path (the trilinear
  // fetch of this map dominates the frame), converted here rather than by the
  // driver, which is what keeps the upload short.
  // One pass encodes and flips (GL's rows run bottom-up), where convertTo,
  // cvtColor and a flip took three. On one thread on purpose: this runs on
  // the editor's UI thread while the scheduler's cook fills TBB's workers,
  // and a parallel loop there would let the UI thread pick up a stripe of
  // that cook while it waits for its own.
  const cv::Mat rgba = encodeNormalTexels(normals, false);
  // Two texture objects, the current map's and the one before it: the
  // editor alternates between a quarter-resolution proxy and the full map,
  // and giving each size its own object lets the driver keep its storage.
  // Respecifying one texture at another size made llvmpipe allocate the
  // 4096x2048 map's 45 MB afresh at every full result (first touches of
  // memory cost about 2.8 ms per MiB on these VMs): 230-320 ms of the UI
  // thread, against about 40 ms into kept storage.
  if (rgba.size() != normalSize_) {
    std::swap(normalTex_, spareNormalTex_);
    std::swap(normalSize_, spareNormalSize_);
    if (!normalTex_) gl_.GenTextures(1, &normalTex_);
  }
  normalSize_ = rgba.size();
  uploadNormalMipmaps(normalTex_, rgba, normalMipLevels(normals));
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (anisotropy_ && anisotropyLevel_ > 1) gl_.TexParameterf(GL_TEXTURE_2D, kMaxAnisotropy, float(anisotropyLevel_));
  ++uploads_;
}

void PreviewRenderer::setEnvironment(const PrefilteredEnvironment& environment) { environment_.upload(environment); }

void PreviewRenderer::setAlbedo(const cv::Mat& albedo) {
  if (albedo.depth() != CV_32F || albedo.channels() < 3) throw std::runtime_error("the albedo must be float32 RGB or RGBA");
  std::vector<cv::Mat> ch;
  cv::split(albedo, ch);
  cv::Mat level;
  cv::merge(std::vector<cv::Mat>{ch[0], ch[1], ch[2], cv::Mat(ch[0].size(), CV_32F, cv::Scalar(1))}, level);
  // sRGB-encoded RGBA8, decoded in the shader (PreviewShaders.h, albedoLinear):
  // llvmpipe filters plain RGBA8 on its fast path and sRGB textures on its
  // general one. The mip levels are averaged here in linear light, as an
  // sRGB texture's would be; only the bilinear blend between neighbouring
  // texels of a level happens on encoded values.
  gl_.BindTexture(GL_TEXTURE_2D, albedoTex_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (int i = 0;; ++i) {
    cv::Mat encoded = level.clone();
    forEachPixel<cv::Vec4f>(encoded, [](cv::Vec4f& p) {
      for (int c = 0; c < 3; ++c) {
        const float l = std::clamp(p[c], 0.0f, 1.0f);
        p[c] = l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
      }
    });
    cv::Mat rgba8;
    encoded.convertTo(rgba8, CV_8UC4, 255.0);
    const cv::Mat up = flipForUpload(rgba8);
    gl_.TexImage2D(GL_TEXTURE_2D, i, GL_RGBA8, up.cols, up.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, up.data);
    if (level.cols == 1 && level.rows == 1) break;
    cv::resize(level, level, cv::Size(std::max(1, level.cols / 2), std::max(1, level.rows / 2)), 0, 0, cv::INTER_AREA);
  }
  // The albedo varies slowly: bilinear from the nearest mip level is
  // indistinguishable and saves a second trilinear fetch per pixel.
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  ++uploads_;
}

// The normal map's level 0 (RGBA8, rows bottom-up) and the levels below it
// with their normals' spread in alpha (NormalVariance.h) into `texture`,
// trilinear; the texture stays bound for further parameters.
void PreviewRenderer::uploadNormalMipmaps(unsigned texture, const cv::Mat& level0, const std::vector<cv::Mat>& levels) {
  gl_.BindTexture(GL_TEXTURE_2D, texture);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, level0.cols, level0.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, level0.data);
  for (std::size_t i = 0; i < levels.size(); ++i)
    gl_.TexImage2D(GL_TEXTURE_2D, GLint(i + 1), GL_RGBA8, levels[i].cols, levels[i].rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, levels[i].data);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(levels.size()));
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

void PreviewRenderer::bindLookupTable(unsigned& texture, int unit, int sampler, const std::function<const float*(int&, int&)>& table) {
  if (!texture) {
    int w = 0, h = 0;
    const float* rgba = table(w, h);
    gl::uploadFloatTable(gl_, texture, GL_TEXTURE0 + GLenum(unit), w, h, rgba);
  }
  gl_.ActiveTexture(GL_TEXTURE0 + GLenum(unit));
  gl_.BindTexture(GL_TEXTURE_2D, texture);
  gl_.Uniform1i(sampler, unit);
}

// The pixel shader's lobes (LobeTable.h), rebuilt when the BRDF changes:
// for plain frames the summed lobes (one bilinear fetch); for specular
// anti-aliasing the mirror lobes' variance layers and the other lobes' plain
// table (PrefilteredLobes.h: 5 ms of a BRDF edit and a 16 MiB upload, the
// plain table alone 1.5 ms), each built at the first frame that needs it.
void PreviewRenderer::updateLobeTable(const LafortuneBrdf& brdf, bool layered) {
  if (lobeTableBuilds_ == 0 || !(brdf == lobeTableBrdf_)) {
    lobeTableBrdf_ = brdf;
    plainLobeTableCurrent_ = layeredLobeTablesCurrent_ = false;
  }
  if (layered ? layeredLobeTablesCurrent_ : plainLobeTableCurrent_) return;
  if (layered) {
    const PrefilteredLobeTables t = tabulatePrefilteredLobes(brdf, kLobeTableSize, kLobeTableLayers);
    gl::uploadFloatTable3D(gl_, layeredLobeTex_, GL_TEXTURE2, t.mirror.size, t.mirror.size, t.mirror.layers, t.mirror.log2Rgba.data());
    gl::uploadFloatTable(gl_, otherLobeTex_, GL_TEXTURE7, t.other.size, t.other.size, t.other.log2Rgba.data());
    mirrorLobeShape_ = t.shape;
    layeredLobeTablesCurrent_ = true;
  } else {
    const LobeTable t = tabulateLobes(brdf, kLobeTableSize, 1);
    gl::uploadFloatTable(gl_, lobeTex_, GL_TEXTURE2, t.size, t.size, t.log2Rgba.data());
    plainLobeTableCurrent_ = true;
  }
  ++lobeTableBuilds_;
}

PreviewRenderer::Program& PreviewRenderer::program(const PreviewSettings& s) {
  const int lights = std::clamp(static_cast<int>(s.lights.size()), 1, 4);
  const bool soften = s.scattering && s.softenDiffuse && s.fineStructure;
  const bool toksvig = toksvigOn(s);
  const int index = 512 * (toksvig ? 1 : 0) + 256 * (soften ? 1 : 0) + 128 * (s.scattering ? 1 : 0) + 64 * (environmentOn(s) ? 1 : 0) + 32 * (mikkTSpace_ ? 1 : 0) + 8 * (lights - 1) + (s.specular == SpecularMode::Pixel ? 4 : 0) +
                    (s.fineStructure ? 2 : 0) + (s.output == PreviewOutput::Display ? 1 : 0);
  if (programs_[index]) return *programs_[index];
  std::string defines = "#version 330 core\n#define LIGHT_COUNT " + std::to_string(lights) + "\n";
  defines += s.specular == SpecularMode::Pixel ? "#define SPECULAR_PIXEL\n" : "#define SPECULAR_VERTEX\n";
  if (s.fineStructure) defines += "#define FINE_STRUCTURE\n";
  if (s.output == PreviewOutput::Display) defines += "#define DISPLAY_OUTPUT\n";
  if (mikkTSpace_) defines += "#define BASIS_MIKKTSPACE\n";
  if (environmentOn(s)) defines += "#define ENVIRONMENT\n";
  if (s.scattering) defines += "#define SCATTERING\n";
  if (soften) defines += "#define SOFTEN_DIFFUSE\n";
  if (toksvig)
    defines += "#define TOKSVIG\n#define NORMAL_VARIANCE_KNEE " + std::to_string(kNormalVarianceKnee) + "\n#define NORMAL_VARIANCE_LOG2_RANGE " +
               std::to_string(std::log2(1.0 + double(kMaxNormalVariance) / double(kNormalVarianceKnee))) + "\n";
  auto p = std::make_unique<Program>();
  p->id = gl::buildProgram(gl_, defines + shaders::kLafortune + shaders::kVertex,
                           defines + shaders::kLobeTable + shaders::kToneMap + shaders::kEnvironment + shaders::kFragment);
  auto loc = [&](const char* name) { return gl_.GetUniformLocation(p->id, name); };
  p->viewProj = loc("uViewProj");
  p->model = loc("uModel");
  p->cameraObj = loc("uCameraObj");
  p->lightObj = loc("uLightObj");
  p->lightE = loc("uLightE");
  p->cxy = loc("uCxy");
  p->cz = loc("uCz");
  p->n = loc("uN");
  p->normalMap = loc("uNormalMap");
  p->albedo = loc("uAlbedo");
  p->diffuseScale = loc("uDiffuseScale");
  p->exposure = loc("uExposure");
  p->toneMap = loc("uToneMap");
  p->lobeTable = loc("uLobeTable");
  p->lobeTableScale = loc("uLobeTableScale");
  p->normalRepeat = loc("uNormalRepeat");
  p->albedoRepeat = loc("uAlbedoRepeat");
  p->scattering = loc("uScattering");
  p->scatteringCoord = loc("uScatteringCoord");
  p->curvatureScale = loc("uCurvatureScale");
  p->softenLevels = loc("uSoftenLevels");
  p->lobeLayerCoord = loc("uLobeLayerCoord");
  p->diffuseSpread = loc("uDiffuseSpread");
  p->diffuseSpreadCoord = loc("uDiffuseSpreadCoord");
  p->otherLobeTable = loc("uOtherLobeTable");
  p->mirrorLobeShape = loc("uMirrorLobeShape");
  programs_[index] = std::move(p);
  return *programs_[index];
}

glm::vec3 PreviewRenderer::cameraPosition(const PreviewSettings& s) const {
  const glm::vec3 target = 0.5f * (boundsMin_ + boundsMax_) + glm::vec3(0, s.camera.targetHeight, 0);
  const float az = glm::radians(s.camera.azimuthDeg), el = glm::radians(s.camera.elevationDeg);
  return target + s.camera.distance * glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

glm::mat4 PreviewRenderer::viewProjection(const PreviewSettings& s) const {
  const glm::vec3 target = 0.5f * (boundsMin_ + boundsMax_) + glm::vec3(0, s.camera.targetHeight, 0);
  const glm::mat4 view = glm::lookAt(cameraPosition(s), target, glm::vec3(0, 1, 0));
  const float radius = 0.5f * glm::length(boundsMax_ - boundsMin_);
  const float nearPlane = std::max(1e-3f * s.camera.distance, s.camera.distance - 2.0f * radius);
  const glm::mat4 proj = glm::perspective(glm::radians(s.camera.fovDeg), float(s.width) / float(s.height), nearPlane,
                                          s.camera.distance + 2.0f * radius);
  return proj * view;
}

void PreviewRenderer::draw(const PreviewSettings& s) {
  if (s.lights.size() > 4) throw std::runtime_error("the preview takes at most 4 lights");
  Program& p = program(s);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.Enable(GL_CULL_FACE);
  gl_.ClearColor(s.background.x, s.background.y, s.background.z, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (environmentOn(s) && s.environment.background)
    environment_.drawBackground(viewProjection(s), cameraPosition(s), s.environment, s.exposure, s.toneMap,
                                s.output == PreviewOutput::Display);
  if (indexCount_ == 0) return;
  gl_.UseProgram(p.id);
  const glm::mat4 model(1.0f), modelInv = glm::inverse(model);
  gl_.UniformMatrix4fv(p.viewProj, 1, GL_FALSE, glm::value_ptr(viewProjection(s)));
  gl_.UniformMatrix4fv(p.model, 1, GL_FALSE, glm::value_ptr(model));
  const glm::vec3 camObj = glm::vec3(modelInv * glm::vec4(cameraPosition(s), 1.0f));
  gl_.Uniform3fv(p.cameraObj, 1, glm::value_ptr(camObj));
  // With no light, one black light: the programs always have at least one.
  const int count = std::max(1, static_cast<int>(s.lights.size()));
  std::array<glm::vec4, 4> lightObj{};
  std::array<glm::vec3, 4> lightE{};
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const PreviewLight& l = s.lights[i];
    // The paper: the light is brought into object space with the inverse object-to-world matrix.
    lightObj[i] = modelInv * glm::vec4(l.position, l.directional ? 0.0f : 1.0f);
    lightE[i] = l.color * l.intensity;
  }
  if (s.lights.empty()) lightObj[0] = glm::vec4(0, 0, 1, 0);
  gl_.Uniform4fv(p.lightObj, count, glm::value_ptr(lightObj[0]));
  gl_.Uniform3fv(p.lightE, count, glm::value_ptr(lightE[0]));
  std::array<glm::vec3, 3> cxy, cz, n;
  for (int i = 0; i < 3; ++i) {
    cxy[i] = s.brdf.lobes[i].cxy;
    cz[i] = s.brdf.lobes[i].cz;
    n[i] = s.brdf.lobes[i].n;
  }
  gl_.Uniform3fv(p.cxy, 3, glm::value_ptr(cxy[0]));
  gl_.Uniform3fv(p.cz, 3, glm::value_ptr(cz[0]));
  gl_.Uniform3fv(p.n, 3, glm::value_ptr(n[0]));
  gl_.Uniform1f(p.diffuseScale, s.diffuseScale);
  gl_.Uniform1f(p.exposure, s.exposure);
  gl_.Uniform1i(p.toneMap, s.toneMap ? 1 : 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, normalTex_);
  gl_.Uniform1i(p.normalMap, 0);
  // A face map wraps around the head in u only; a tiled map repeats in v too.
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, s.normalMapRepeat.y != 1.0f ? GL_REPEAT : GL_CLAMP_TO_EDGE);
  gl_.Uniform2f(p.normalRepeat, s.normalMapRepeat.x, s.normalMapRepeat.y);
  gl_.Uniform2f(p.albedoRepeat, s.albedoRepeat.x, s.albedoRepeat.y);
  gl_.ActiveTexture(GL_TEXTURE1);
  gl_.BindTexture(GL_TEXTURE_2D, albedoTex_);
  gl_.Uniform1i(p.albedo, 1);
  if (s.specular == SpecularMode::Pixel) {
    updateLobeTable(s.brdf, toksvigOn(s));
    gl_.ActiveTexture(GL_TEXTURE2);
    if (toksvigOn(s)) {
      gl_.BindTexture(GL_TEXTURE_3D, layeredLobeTex_);
      gl_.ActiveTexture(GL_TEXTURE7);
      gl_.BindTexture(GL_TEXTURE_2D, otherLobeTex_);
      gl_.Uniform1i(p.otherLobeTable, 7);
      const float shape[3] = {mirrorLobeShape_.a, mirrorLobeShape_.b, mirrorLobeShape_.n};
      gl_.Uniform3fv(p.mirrorLobeShape, 1, shape);
    } else {
      gl_.BindTexture(GL_TEXTURE_2D, lobeTex_);
    }
    gl_.Uniform1i(p.lobeTable, 2);
    gl_.Uniform1f(p.lobeTableScale, lobeTableScale(kLobeTableSize));
    gl_.ActiveTexture(GL_TEXTURE0);
  }
  if (s.scattering) {
    bindLookupTable(scatteringTex_, 5, p.scattering, [](int& w, int& h) {
      static const ScatteringTable table = tabulateScattering(kScatteringTableWidth, kScatteringTableHeight);
      w = table.width;
      h = table.height;
      return table.rgba.data();
    });
    // Texel centres: N·L in [-1, 1] to [0.5, w - 0.5] / w.
    const float w = kScatteringTableWidth;
    gl_.Uniform2f(p.scatteringCoord, 0.5f * (w - 1.0f) / w, 0.5f);
    const float h = kScatteringTableHeight;
    // Curvature per mesh unit to the table's y texel centres.
    gl_.Uniform2f(p.curvatureScale, (h - 1.0f) / h / (s.meshUnitMm * kMaxScatteringCurvature), 0.5f / h);
    gl_.Uniform1f(p.softenLevels, s.softenLevels);
    gl_.ActiveTexture(GL_TEXTURE0);
  }
  if (environmentOn(s)) environment_.bindForShading(p.id, s.brdf, s.environment);
  if (toksvigOn(s)) {
    // The map's alpha (the encoded variance) to the layers' texel centres, for the lobes and the diffuse.
    const float layers = float(kLobeTableLayers);
    gl_.Uniform2f(p.lobeLayerCoord, (layers - 1.0f) / layers, 0.5f / layers);
    bindLookupTable(diffuseSpreadTex_, 6, p.diffuseSpread, [](int& w, int& h) {
      static const DiffuseSpreadTable table = tabulateDiffuseSpread(kDiffuseSpreadSize, kLobeTableLayers);
      w = table.size;
      h = table.layers;
      return table.rgba.data();
    });
    const float w = float(kDiffuseSpreadSize);
    gl_.Uniform2f(p.diffuseSpreadCoord, 0.5f * (w - 1.0f) / w, 0.5f);
    gl_.ActiveTexture(GL_TEXTURE0);
  }
  gl_.BindVertexArray(vao_);
  // The model matrix is the identity: the camera is already in object space.
  const std::vector<glm::ivec2> runs =
      clusterCulling_ ? visibleTriangleRuns(clusters_, camObj) : std::vector<glm::ivec2>{{0, indexCount_ / 3}};
  std::vector<GLsizei> counts;
  std::vector<const void*> offsets;
  trianglesSubmitted_ = 0;
  for (const glm::ivec2& r : runs) {
    counts.push_back(3 * r.y);
    offsets.push_back(reinterpret_cast<const void*>(std::size_t(r.x) * sizeof(glm::uvec3)));
    trianglesSubmitted_ += r.y;
  }
  if (!runs.empty()) gl_.MultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, offsets.data(), GLsizei(runs.size()));
  gl_.BindVertexArray(0);
}

void PreviewRenderer::ensureTarget(const PreviewSettings& s) {
  const int samples = std::max(1, s.samples);
  if (fboResolve_ && targetW_ == s.width && targetH_ == s.height && targetSamples_ == samples && targetOutput_ == s.output) return;
  if (!fboResolve_) {
    gl_.GenFramebuffers(1, &fboMsaa_);
    gl_.GenFramebuffers(1, &fboResolve_);
    gl_.GenRenderbuffers(1, &rbColorMsaa_);
    gl_.GenRenderbuffers(1, &rbDepth_);
    gl_.GenRenderbuffers(1, &rbColor_);
  }
  const GLenum format = s.output == PreviewOutput::Display ? GL_RGBA8 : GL_RGBA16F;
  gl_.BindRenderbuffer(GL_RENDERBUFFER, rbColorMsaa_);
  gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, format, s.width, s.height);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, rbDepth_);
  gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_DEPTH_COMPONENT24, s.width, s.height);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fboMsaa_);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbColorMsaa_);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rbDepth_);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("the preview framebuffer is incomplete (" + std::to_string(s.width) + "x" + std::to_string(s.height) +
                             ", " + std::to_string(samples) + " samples)");
  gl_.BindRenderbuffer(GL_RENDERBUFFER, rbColor_);
  gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, format, s.width, s.height);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fboResolve_);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbColor_);
  targetW_ = s.width;
  targetH_ = s.height;
  targetSamples_ = samples;
  targetOutput_ = s.output;
}

void PreviewRenderer::renderFrame(const PreviewSettings& s) {
  if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
    throw std::runtime_error("render size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is out of range");
  ensureTarget(s);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fboMsaa_);
  gl_.Viewport(0, 0, s.width, s.height);
  draw(s);
  // Without multisampling the first framebuffer is already the image: no resolve copy.
  if (targetSamples_ > 1) {
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fboMsaa_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fboResolve_);
    gl_.BlitFramebuffer(0, 0, s.width, s.height, 0, 0, s.width, s.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl_.Finish();
}

cv::Mat PreviewRenderer::render(const PreviewSettings& s) {
  renderFrame(s);
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, targetSamples_ > 1 ? fboResolve_ : fboMsaa_);
  cv::Mat rgba(s.height, s.width, CV_32FC4);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl_.ReadPixels(0, 0, s.width, s.height, GL_RGBA, GL_FLOAT, rgba.data);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
  if (const GLenum err = gl_.GetError(); err != GL_NO_ERROR) throw std::runtime_error("OpenGL error " + std::to_string(err) + " while rendering");
  cv::Mat rgb;
  cv::cvtColor(rgba, rgb, cv::COLOR_RGBA2RGB);
  cv::flip(rgb, rgb, 0);  // GL's first row is the bottom
  return rgb;
}

}  // namespace skg
