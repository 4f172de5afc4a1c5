#pragma once
// Back-face culling of whole clusters of triangles, before the draw.
//
// llvmpipe runs the vertex shader, clipping and primitive assembly for every
// triangle of a draw on the application thread, before any rasterisation
// starts; the back faces, about half of a head, are only rejected in its
// triangle setup. Dropping clusters that face away entirely skips that work.
// GL's own culling stays on for the triangles of the clusters that are kept.
//
// A cluster is a run of consecutive triangles of the order
// spatiallyCoherentOrder gives (triangles sorted along a Morton curve of
// their centroids, so that a run is a compact patch; a grid's row-major
// order would make runs that wrap around the head). It keeps a bounding
// sphere and a cone bounding its faces' normals. Seen from a point outside
// the sphere, every triangle faces away when the angle between the cone's
// axis and the direction to the sphere's centre is at most 90 degrees minus
// the cone's half-angle minus the sphere's angular radius: the test is
// conservative, never drops a triangle that faces the viewer.

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace skg {

struct TriangleCluster {
  int first = 0, count = 0;  // triangles [first, first + count)
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
  glm::vec3 axis{0.0f};
  float halfAngle = 1.5707964f;  // radians; >= pi/2: never culled (normals spread over a hemisphere or more)
};

// The triangles reordered along a Morton (Z-order) curve of their centroids.
std::vector<glm::uvec3> spatiallyCoherentOrder(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles);

std::vector<TriangleCluster> buildTriangleClusters(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles,
                                                   int trianglesPerCluster = 32);

// Whether every triangle of the cluster faces away from a viewer at `eye`.
bool clusterFacesAway(const TriangleCluster& c, const glm::vec3& eye);

// Runs of consecutive triangles to draw from `eye`: (first triangle, count) pairs, adjacent kept clusters merged.
std::vector<glm::ivec2> visibleTriangleRuns(const std::vector<TriangleCluster>& clusters, const glm::vec3& eye);

}  // namespace skg
