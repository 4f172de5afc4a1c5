#pragma once
// Small adjacency tools the head's charts, its UV atlas, its seams and the
// conformal map's coarsening share.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

namespace skg {

// Union-find with path halving. join makes the smaller root lead, so each
// set's representative is its smallest member whatever the order of joins.
struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t(0)); }
  std::size_t find(std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// An undirected edge between two vertex indices.
inline std::uint64_t edgeKey(unsigned a, unsigned b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

// Each edge (edgeKey) and the triangles on it, in triangle order.
std::unordered_map<std::uint64_t, std::vector<std::size_t>> trianglesByEdge(const std::vector<glm::uvec3>& triangles);

// One id per distinct position, numbered in order of first appearance: the
// copies a UV seam splits a vertex into share one.
std::vector<unsigned> weldedVertexIds(const std::vector<glm::vec3>& positions);

}  // namespace skg
