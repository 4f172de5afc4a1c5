#pragma once
// A probe render: what the albedo shows where, lit from the camera with no
// specular, no normal map, no tone mapping, linear. The GPU's depth test then
// says which texels of a marker albedo are in sight at each pixel.
#include "preview/PreviewRenderer.h"

namespace skg::test {

inline PreviewSettings albedoProbe(const PreviewRenderer& r, PreviewSettings view, float exposure) {
  view.output = PreviewOutput::Linear;
  view.toneMap = false;
  view.fineStructure = false;
  view.specularAntialiasing = false;
  view.exposure = exposure;
  for (auto& lobe : view.brdf.lobes) lobe = {glm::vec3(0), glm::vec3(0), glm::vec3(1)};
  view.lights = {PreviewLight{r.cameraPosition(view), false, glm::vec3(1), 1.0f}};
  return view;
}

}  // namespace skg::test
