#pragma once
// Meshing an implicit surface: naive surface nets (Gibson 1998) on a regular
// grid, then every vertex projected onto the zero level by Newton steps.
//
// The field is sampled only near the surface: the grid is visited in blocks of
// 8^3 cells, and a block whose centre is further from the surface than its
// half-diagonal (times a safety factor, the field being a distance bound)
// keeps that sign everywhere. Each cell whose corners change sign gets one
// vertex at the mean of its edges' crossings; each grid edge that changes sign
// gets a quad joining the four cells around it, wound so that it faces the
// positive (outside) side, split into two triangles along its shorter
// diagonal. A closed surface that crosses no grid boundary gives a closed,
// consistently wound mesh; features thinner than about two cells may pinch
// (the caller checks manifoldness).

#include <functional>

#include <glm/glm.hpp>

#include "graph_runtime/values/MeshValue.h"

namespace skg {

struct SurfaceNetOptions {
  glm::dvec3 lo{0.0}, hi{1.0};  // the grid's box; the surface must lie inside it
  double cell = 0.01;           // grid spacing, in the field's units
  int projectionSteps = 3;      // Newton steps onto the zero level (each moves at most one cell)
};

using ImplicitField = std::function<double(const glm::dvec3&)>;

// The field's gradient by central differences of step h.
glm::dvec3 fieldGradient(const ImplicitField& field, const glm::dvec3& p, double h);

// p moved toward the field's zero level by `steps` Newton steps along that
// gradient, each at most maxStep long (stopping where the gradient vanishes).
glm::dvec3 projectOntoZeroLevel(const ImplicitField& field, glm::dvec3 p, int steps, double h, double maxStep);

// field(p) < 0 inside. Normals are the normalised gradient at each vertex.
// Throws std::invalid_argument on a box or cell that gives no grid or more
// than 2^31 samples.
MeshData meshImplicitSurface(const ImplicitField& field, const SurfaceNetOptions& options);

}  // namespace skg
