#pragma once
// Least-squares conformal maps (Lévy, Petitjean, Ray & Maillot 2002): the
// flattening of a disk-like patch of triangles that keeps angles as well as a
// least-squares fit can, so texels stay square (anisotropy near 1) while their
// size may vary over the patch.
//
// Per triangle, in its own orthonormal frame, u and v are linear and the
// Cauchy-Riemann residuals du/dx - dv/dy and du/dy + dv/dx, weighted by the
// square root of its area, are minimised over all triangles together; two
// pinned vertices (the pair furthest apart) fix the similarity the energy
// leaves free. The normal equations are solved by Jacobi-preconditioned
// conjugate gradients, started from the same problem solved on a coarser
// patch (vertices clustered by a grid of three edge lengths, recursively) and
// carried back by each cluster's linear fit, serially in a fixed order, so the
// map is deterministic. Orientation follows the
// triangles' winding: a patch wound counter-clockwise seen from outside maps
// counter-clockwise, never mirrored.

#include <vector>

#include <glm/glm.hpp>

namespace skg {

struct ConformalMapOptions {
  int maxIterations = 20000;
  // Relative residual of the normal equations. The map's broad shape is
  // what converges slowest, so a loose tolerance is only safe from a good
  // start (UvAtlas: a projection and the multilevel start, 1e-4).
  double tolerance = 1e-7;
  // The two pinned vertices; -1: the pair furthest apart. Where the patch is
  // symmetric, a symmetric pair keeps the map symmetric.
  int pinA = -1, pinB = -1;
};

struct ConformalMapResult {
  std::vector<glm::dvec2> uv;  // per vertex, in the positions' units (the pins keep their 3D distance)
  int iterations = 0;
  double residual = 0.0;  // relative, at the end
};

// positions and triangles of one patch (indices into positions); a vertex no
// triangle uses stays at its initial guess. `initial` (may be empty) seeds the
// solve. Throws std::invalid_argument on an empty or degenerate patch.
ConformalMapResult conformalMap(const std::vector<glm::dvec3>& positions, const std::vector<glm::uvec3>& triangles,
                                const std::vector<glm::dvec2>& initial = {}, const ConformalMapOptions& options = {});

}  // namespace skg
