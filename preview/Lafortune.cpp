#include "Lafortune.h"

#include <cmath>

namespace skg {

LafortuneBrdf LafortuneBrdf::measuredSkin() {
  LafortuneBrdf b;
  b.rhoD = {0.428425f, 0.301341f, 0.331054f};
  b.lobes[0] = {{-1.131747f, -1.016939f, -0.966018f}, {-1.209182f, -1.462488f, -1.222419f}, {6.421658f, 3.699932f, 3.524889f}};
  b.lobes[1] = {{-0.546570f, -0.643533f, -0.638934f}, {0.380123f, 0.410559f, 0.437367f}, {3.685044f, 4.266495f, 4.539742f}};
  b.lobes[2] = {{-0.998888f, -1.020153f, -1.027479f}, {0.857998f, 0.703913f, 0.573625f}, {64.208486f, 63.919687f, 43.809866f}};
  return b;
}

glm::vec3 lafortuneSpecular(const LafortuneBrdf& brdf, const glm::vec3& u, const glm::vec3& v, const glm::vec3& n) {
  const float uz = glm::dot(u, n), vz = glm::dot(v, n);
  const float xy = glm::dot(u, v) - uz * vz;
  glm::vec3 f(0.0f);
  for (const LafortuneLobe& l : brdf.lobes)
    for (int c = 0; c < 3; ++c) {
      const float base = l.cxy[c] * xy + l.cz[c] * uz * vz;
      if (base > 0.0f) f[c] += std::pow(base, l.n[c]);
    }
  return f;
}

glm::vec3 lafortuneRadiance(const LafortuneBrdf& brdf, const glm::vec3& albedo, float diffuseScale, const glm::vec3& E,
                            const glm::vec3& L, const glm::vec3& V, const glm::vec3& N) {
  const float ndl = std::max(0.0f, glm::dot(N, L));
  return (albedo * (diffuseScale / 3.14159265f) + lafortuneSpecular(brdf, L, V, N)) * E * ndl;
}

}  // namespace skg
