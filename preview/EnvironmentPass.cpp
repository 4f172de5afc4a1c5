#include "EnvironmentPass.h"

#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "PreviewShaders.h"

namespace skg {
namespace {
constexpr GLenum kCubeMapSeamless = 0x884F;  // GL_TEXTURE_CUBE_MAP_SEAMLESS
}

EnvironmentPass::EnvironmentPass(const gl::Functions& gl) : gl_(gl) {}

EnvironmentPass::~EnvironmentPass() {
  if (cube_) gl_.DeleteTextures(1, &cube_);
  if (lobeAlbedo_) gl_.DeleteTextures(1, &lobeAlbedo_);
  if (emptyVao_) gl_.DeleteVertexArrays(1, &emptyVao_);
  for (unsigned p : backgroundPrograms_)
    if (p) gl_.DeleteProgram(p);
}

void EnvironmentPass::upload(const PrefilteredEnvironment& env) {
  if (env.levels.empty()) throw std::runtime_error("the environment has no levels");
  if (!cube_) gl_.GenTextures(1, &cube_);
  gl_.ActiveTexture(GL_TEXTURE3);
  gl_.BindTexture(GL_TEXTURE_CUBE_MAP, cube_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (std::size_t l = 0; l < env.levels.size(); ++l)
    for (int f = 0; f < 6; ++f) {
      const cv::Mat& m = env.levels[l][std::size_t(f)];
      const cv::Mat packed = m.isContinuous() ? m : m.clone();
      gl_.TexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), GLint(l), GL_RGB16F, packed.cols, packed.rows, 0, GL_RGB, GL_FLOAT,
                     packed.data);
    }
  gl_.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, GLint(env.levels.size() - 1));
  gl_.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) gl_.TexParameteri(GL_TEXTURE_CUBE_MAP, wrap, GL_CLAMP_TO_EDGE);
  gl_.ActiveTexture(GL_TEXTURE0);
  irradianceSH_ = env.irradianceSH;
  levelCount_ = int(env.levels.size());
}

void EnvironmentPass::updateLobeAlbedo(const LafortuneBrdf& brdf) {
  if (lobeAlbedoBuilds_ > 0 && brdf == lobeAlbedoBrdf_) return;
  const LobeAlbedoTable t = tabulateLobeAlbedo(brdf, kLobeAlbedoSize, kLobeAlbedoLayers);
  gl::uploadFloatTable(gl_, lobeAlbedo_, GL_TEXTURE4, t.size, t.rows(), t.rgba.data());
  lobeAlbedoBrdf_ = brdf;
  ++lobeAlbedoBuilds_;
}

glm::mat3 EnvironmentPass::rotation(const EnvironmentSettings& s) const {
  // Turning the environment by +angle is reading it at -angle.
  return glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(-s.rotationDeg), glm::vec3(0, 1, 0)));
}

void EnvironmentPass::bindForShading(unsigned program, const LafortuneBrdf& brdf, const EnvironmentSettings& s) {
  updateLobeAlbedo(brdf);
  gl_.ActiveTexture(GL_TEXTURE3);
  gl_.BindTexture(GL_TEXTURE_CUBE_MAP, cube_);
  gl_.ActiveTexture(GL_TEXTURE4);
  gl_.BindTexture(GL_TEXTURE_2D, lobeAlbedo_);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.Enable(kCubeMapSeamless);
  auto loc = [&](const char* name) { return gl_.GetUniformLocation(program, name); };
  gl_.Uniform1i(loc("uEnvironment"), 3);
  gl_.Uniform1i(loc("uLobeAlbedo"), 4);
  gl_.Uniform3fv(loc("uIrradianceSH"), 9, glm::value_ptr(irradianceSH_[0]));
  glm::vec3 shape[3];
  for (int i = 0; i < 3; ++i) {
    const LafortuneLobe& l = brdf.lobes[std::size_t(i)];
    shape[i] = glm::vec3(l.cxy.y, l.cz.y, levelForExponent((l.n.x + l.n.y + l.n.z) / 3.0f, levelCount_));
  }
  gl_.Uniform3fv(loc("uLobeShape"), 3, glm::value_ptr(shape[0]));
  const glm::mat3 r = rotation(s);
  gl_.UniformMatrix3fv(loc("uEnvRotation"), 1, GL_FALSE, glm::value_ptr(r));
  gl_.Uniform1f(loc("uEnvIntensity"), s.intensity);
  // n.v = 0 and 1 at the first and last texel centres.
  const float n = float(kLobeAlbedoSize);
  gl_.Uniform2f(loc("uLobeAlbedoCoord"), (n - 1.0f) / n, 0.5f / n);
  gl_.Uniform2f(loc("uLobeAlbedoRows"), float(kLobeAlbedoLayers), 1.0f / float(LobeAlbedoTable::rowsFor(kLobeAlbedoLayers)));
}

void EnvironmentPass::drawBackground(const glm::mat4& viewProjection, const glm::vec3& camera, const EnvironmentSettings& s,
                                     float exposure, bool toneMap, bool display) {
  unsigned& program = backgroundPrograms_[display ? 1 : 0];
  if (!program) {
    const std::string defines = std::string("#version 330 core\n") + (display ? "#define DISPLAY_OUTPUT\n" : "");
    program = gl::buildProgram(gl_, defines + shaders::kBackgroundVertex, defines + shaders::kToneMap + shaders::kBackgroundFragment);
  }
  if (!emptyVao_) gl_.GenVertexArrays(1, &emptyVao_);
  gl_.UseProgram(program);
  auto loc = [&](const char* name) { return gl_.GetUniformLocation(program, name); };
  const glm::mat4 inverse = glm::inverse(viewProjection);
  const glm::mat3 r = rotation(s);
  gl_.UniformMatrix4fv(loc("uInverseViewProj"), 1, GL_FALSE, glm::value_ptr(inverse));
  gl_.Uniform3fv(loc("uCamera"), 1, glm::value_ptr(camera));
  gl_.UniformMatrix3fv(loc("uEnvRotation"), 1, GL_FALSE, glm::value_ptr(r));
  gl_.Uniform1f(loc("uEnvIntensity"), s.intensity);
  gl_.Uniform1f(loc("uLevel"), s.backgroundLevel);
  gl_.Uniform1f(loc("uExposure"), exposure);
  gl_.Uniform1i(loc("uToneMap"), toneMap ? 1 : 0);
  gl_.Uniform1i(loc("uEnvironment"), 3);
  gl_.ActiveTexture(GL_TEXTURE3);
  gl_.BindTexture(GL_TEXTURE_CUBE_MAP, cube_);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.Enable(kCubeMapSeamless);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.DepthMask(GL_FALSE);
  gl_.BindVertexArray(emptyVao_);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);
  gl_.BindVertexArray(0);
  gl_.DepthMask(GL_TRUE);
  gl_.Enable(GL_DEPTH_TEST);
}

}  // namespace skg
