#include "GltfSpecularFit.h"

#include <cmath>
#include <vector>

namespace skg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

glm::dvec3 direction(double thetaDeg, double phiDeg) {
  const double t = thetaDeg * kDeg, p = phiDeg * kDeg;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

double meanLafortune(const LafortuneBrdf& brdf, const glm::dvec3& l, const glm::dvec3& v) {
  const glm::vec3 f = lafortuneSpecular(brdf, glm::vec3(l), glm::vec3(v), glm::vec3(0, 0, 1));
  return (double(f.r) + f.g + f.b) / 3.0;
}

// glTF's specular without the factor (linear in it): D * V * Fresnel shape.
double gltfShape(double roughness, const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(roughness, 1.0, l, v); }

struct Sample {
  glm::dvec3 l, v;
  double weight;  // solid angles x cos(theta_o); the light's cos(theta_i) is in the values
};

}  // namespace

double gltfDielectricSpecular(double roughness, double specularFactor, const glm::dvec3& l, const glm::dvec3& v) {
  const double nl = l.z, nv = v.z;
  if (nl <= 0 || nv <= 0) return 0;
  const glm::dvec3 h = glm::normalize(l + v);
  const double a2 = std::pow(roughness, 4.0);  // alpha = roughness^2
  const double nh = h.z, vh = glm::dot(v, h);
  const double denom = nh * nh * (a2 - 1.0) + 1.0;
  const double D = a2 / (kPi * denom * denom);
  const double V = 1.0 / ((nl + std::sqrt(a2 + (1.0 - a2) * nl * nl)) * (nv + std::sqrt(a2 + (1.0 - a2) * nv * nv)));
  const double f0 = 0.04 * specularFactor, f90 = specularFactor;
  const double F = f0 + (f90 - f0) * std::pow(1.0 - std::abs(vh), 5.0);
  return F * D * V;
}

GltfSpecularFit fitGltfSpecular(const LafortuneBrdf& brdf) {
  return fitGltfSpecularTo([&brdf](const glm::dvec3& l, const glm::dvec3& v) { return meanLafortune(brdf, l, v); });
}

GltfSpecularFit fitGltfSpecularTo(const std::function<double(const glm::dvec3&, const glm::dvec3&)>& brdf) {
  constexpr double kStep = 5.0;
  const double viewBins[4] = {0.0, 30.0, 60.0, 80.0};
  std::vector<Sample> samples;
  std::vector<double> target;
  for (double to = kStep / 2; to < 90.0; to += kStep)
    for (double ti = kStep / 2; ti < 90.0; ti += kStep)
      for (double phi = kStep / 2; phi < 180.0; phi += kStep) {
        const glm::dvec3 l = direction(ti, phi), v = direction(to, 0.0);
        const double dOmega = std::sin(ti * kDeg) * (kStep * kDeg) * (kStep * kDeg);
        samples.push_back({l, v, dOmega * std::sin(to * kDeg) * v.z});
        target.push_back(brdf(l, v) * l.z);
      }
  // Directional albedo: the hemisphere of lights for each of the four viewers
  // (the grid's phi covers half of it; the lobes are symmetric in phi).
  auto albedo = [&](auto&& f, double thetaO) {
    double sum = 0;
    const glm::dvec3 v = thetaO == 0.0 ? glm::dvec3(0, 0, 1) : direction(thetaO, 0.0);
    for (double ti = 0.25; ti < 90.0; ti += 0.5)
      for (double phi = 0.5; phi < 180.0; phi += 1.0) {
        const glm::dvec3 l = direction(ti, phi);
        sum += f(l, v) * l.z * std::sin(ti * kDeg) * (0.5 * kDeg) * (1.0 * kDeg) * 2.0;
      }
    return sum;
  };

  GltfSpecularFit best;
  double bestError = INFINITY, targetEnergy = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) targetEnergy += samples[i].weight * target[i] * target[i];
  std::vector<double> model(samples.size());
  for (double r = 0.05; r <= 1.0 + 1e-9; r += 0.0025) {
    double fg = 0, gg = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      model[i] = gltfShape(r, samples[i].l, samples[i].v) * samples[i].l.z;
      fg += samples[i].weight * target[i] * model[i];
      gg += samples[i].weight * model[i] * model[i];
    }
    const double s = std::clamp(gg > 0 ? fg / gg : 0.0, 0.0, 1.0);
    double err = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double d = s * model[i] - target[i];
      err += samples[i].weight * d * d;
    }
    if (err < bestError) {
      bestError = err;
      best.roughness = static_cast<float>(r);
      best.specularFactor = static_cast<float>(s);
    }
  }
  best.relativeRmsError = std::sqrt(bestError / targetEnergy);
  for (int k = 0; k < 4; ++k) {
    best.albedoLafortune[k] = albedo(brdf, viewBins[k]);
    best.albedoGltf[k] = albedo(
        [&](const glm::dvec3& l, const glm::dvec3& v) { return gltfDielectricSpecular(best.roughness, best.specularFactor, l, v); },
        viewBins[k]);
  }
  return best;
}

}  // namespace skg
