#pragma once
// The GL side of the preview's image-based lighting (EnvironmentLighting.h):
// the prefiltered cube and the lobes' directional-albedo table as textures,
// the uniforms a shading program with ENVIRONMENT reads, and the background
// pass that shows the environment behind the head. The cube is uploaded once
// per environment; the albedo table is rebuilt only when the BRDF changes
// (about a millisecond), so BRDF edits stay real-time with the environment on.

#include <array>

#include <glm/glm.hpp>

#include "EnvironmentLighting.h"
#include "GLFunctions.h"
#include "Lafortune.h"

namespace skg {

struct EnvironmentSettings {
  bool enabled = false;     // light the head with the environment set by setEnvironment
  float intensity = 1.0f;   // times the (normalised) environment's radiance
  float rotationDeg = 0.0f; // turns the environment about the vertical axis
  bool background = false;  // show it behind the head instead of the flat background
  float backgroundLevel = 1.0f;  // the cube level shown (0 sharp; each level twice as soft)
};

class EnvironmentPass {
public:
  explicit EnvironmentPass(const gl::Functions& gl);
  ~EnvironmentPass();
  EnvironmentPass(const EnvironmentPass&) = delete;
  EnvironmentPass& operator=(const EnvironmentPass&) = delete;

  void upload(const PrefilteredEnvironment& env);
  bool ready() const { return cube_ != 0; }
  int lobeAlbedoBuilds() const { return lobeAlbedoBuilds_; }

  // Binds the cube (unit 3) and the albedo table (unit 4) and sets `program`'s environment uniforms.
  void bindForShading(unsigned program, const LafortuneBrdf& brdf, const EnvironmentSettings& s);
  // Draws the environment over the whole viewport at the far plane (depth test off, no depth write).
  void drawBackground(const glm::mat4& viewProjection, const glm::vec3& camera, const EnvironmentSettings& s, float exposure,
                      bool toneMap, bool display);

private:
  glm::mat3 rotation(const EnvironmentSettings& s) const;
  void updateLobeAlbedo(const LafortuneBrdf& brdf);

  const gl::Functions& gl_;
  unsigned cube_ = 0, lobeAlbedo_ = 0, emptyVao_ = 0;
  unsigned backgroundPrograms_[2] = {0, 0};  // linear, display
  std::array<glm::vec3, 9> irradianceSH_{};  // the environment's (its faces live in the cube)
  int levelCount_ = 0;
  LafortuneBrdf lobeAlbedoBrdf_;
  int lobeAlbedoBuilds_ = 0;
  static constexpr int kLobeAlbedoSize = 32;
  static constexpr int kLobeAlbedoLayers = 16;  // over the normal map's spread (layer 0: none)
};

}  // namespace skg
