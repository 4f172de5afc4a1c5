// Cluster back-face culling: conservative on real meshes, and worth doing.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/DefaultHead.h"
#include "preview/ClusterCulling.h"

using namespace skg;

namespace {

// Triangles of the culled clusters that face the eye: must be none.
int frontFacingCulled(const MeshData& m, const std::vector<glm::uvec3>& triangles, const std::vector<TriangleCluster>& clusters,
                      const glm::vec3& eye, int* culled) {
  int wrong = 0;
  *culled = 0;
  for (const TriangleCluster& c : clusters) {
    if (!clusterFacesAway(c, eye)) continue;
    *culled += c.count;
    for (int t = c.first; t < c.first + c.count; ++t) {
      const glm::vec3 a = m.positions[triangles[t].x], b = m.positions[triangles[t].y], d = m.positions[triangles[t].z];
      if (glm::dot(glm::cross(b - a, d - a), eye - a) > 0.0f) ++wrong;  // counter-clockwise as seen: front
    }
  }
  return wrong;
}

}  // namespace

TEST(ClusterCulling, NeverDropsAFrontFacingTriangleOfTheHeadAndDropsASixthOfItFromOutside) {
  const MeshData head = makeDefaultHead();
  const std::vector<glm::uvec3> ordered = spatiallyCoherentOrder(head.positions, head.triangles);
  ASSERT_EQ(ordered.size(), head.triangles.size());
  const std::vector<TriangleCluster> clusters = buildTriangleClusters(head.positions, ordered);
  const MeshBounds b = meshBounds(head.positions);
  const glm::vec3 centre = 0.5f * (b.min + b.max);
  int checkedViews = 0;
  for (float azimuth = 0.0f; azimuth < 360.0f; azimuth += 30.0f)
    for (float elevation : {-60.0f, -10.0f, 5.0f, 45.0f, 85.0f})
      for (float distance : {0.3f, 0.55f, 2.0f}) {
        const float az = glm::radians(azimuth), el = glm::radians(elevation);
        const glm::vec3 eye = centre + distance * glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
        int culled = 0;
        EXPECT_EQ(frontFacingCulled(head, ordered, clusters, eye, &culled), 0) << azimuth << " " << elevation << " " << distance;
        if (distance > 0.5f) {
          // From the preview's default camera 39 % of the head faces away and clusters of 32 drop
          // 28 %; the worst of these views drops 19 %.
          EXPECT_GT(culled, int(head.triangles.size()) / 6) << azimuth << " " << elevation << " " << distance;
        }
        ++checkedViews;
      }
  EXPECT_EQ(checkedViews, 180);
}

TEST(ClusterCulling, InsideAClusterOrWithNormalsAllRoundNothingIsCulled) {
  // A closed box as one cluster: its normals span every direction.
  MeshData box;
  for (int i = 0; i < 8; ++i) box.positions.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const std::vector<TriangleCluster> one = buildTriangleClusters(box.positions, box.triangles, 64);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_FALSE(clusterFacesAway(one[0], glm::vec3(0, 0, 10)));
  // A single face seen from behind is culled, from in front or from inside its sphere it is not.
  const std::vector<TriangleCluster> faces = buildTriangleClusters(box.positions, box.triangles, 2);
  ASSERT_EQ(faces.size(), 6u);
  const TriangleCluster& top = faces[3];  // +y face, normal +y
  EXPECT_TRUE(clusterFacesAway(top, glm::vec3(0, -20, 0)));
  EXPECT_FALSE(clusterFacesAway(top, glm::vec3(0, 20, 0)));
  EXPECT_FALSE(clusterFacesAway(top, glm::vec3(0, 0.9f, 0)));
  const std::vector<glm::ivec2> runs = visibleTriangleRuns(faces, glm::vec3(0, 20, 0));
  int drawn = 0;
  for (const glm::ivec2& r : runs) drawn += r.y;
  EXPECT_LT(drawn, 12);
  EXPECT_GT(drawn, 0);
}
