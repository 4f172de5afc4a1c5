#include "AutoLayout.h"

#include <algorithm>
#include <deque>
#include <numeric>
#include <set>

namespace skg {

namespace {

constexpr int kSweeps = 24;

// Crossings between the links from layer l to l + 1, for every l.
int crossings(const std::vector<std::vector<int>>& layers, const std::vector<std::vector<int>>& succs, const std::vector<int>& pos) {
  int total = 0;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) {
    std::vector<std::pair<int, int>> links;
    for (int u : layers[l])
      for (int v : succs[static_cast<std::size_t>(u)]) links.push_back({pos[static_cast<std::size_t>(u)], pos[static_cast<std::size_t>(v)]});
    for (std::size_t i = 0; i < links.size(); ++i)
      for (std::size_t j = i + 1; j < links.size(); ++j)
        if ((links[i].first < links[j].first && links[i].second > links[j].second) ||
            (links[i].first > links[j].first && links[i].second < links[j].second))
          ++total;
  }
  return total;
}

void renumber(const std::vector<std::vector<int>>& layers, std::vector<int>& pos) {
  for (const auto& layer : layers)
    for (std::size_t i = 0; i < layer.size(); ++i) pos[static_cast<std::size_t>(layer[i])] = static_cast<int>(i);
}

}  // namespace

int countCrossings(const std::vector<std::vector<int>>& layers, const std::vector<std::pair<int, int>>& edges) {
  int n = 0;
  for (const auto& layer : layers)
    for (int v : layer) n = std::max(n, v + 1);
  std::vector<std::vector<int>> succs(static_cast<std::size_t>(n));
  for (auto [u, v] : edges)
    if (u >= 0 && v >= 0 && u < n && v < n) succs[static_cast<std::size_t>(u)].push_back(v);
  std::vector<int> pos(static_cast<std::size_t>(n), 0);
  renumber(layers, pos);
  return crossings(layers, succs, pos);
}

std::map<std::string, QPointF> layeredLayout(const std::vector<LayoutBox>& boxes,
                                             const std::vector<std::pair<std::string, std::string>>& edges,
                                             const LayoutOptions& options) {
  const int real = static_cast<int>(boxes.size());
  std::map<std::string, int> index;
  for (int i = 0; i < real; ++i) index.emplace(boxes[static_cast<std::size_t>(i)].id, i);
  std::set<std::pair<int, int>> links;
  for (const auto& [from, to] : edges) {
    auto a = index.find(from), b = index.find(to);
    if (a != index.end() && b != index.end() && a->second != b->second) links.insert({a->second, b->second});
  }

  // 1. Longest-path layers (Kahn's order; what a cycle leaves unvisited stays in layer 0).
  std::vector<std::vector<int>> out(static_cast<std::size_t>(real));
  std::vector<int> indegree(static_cast<std::size_t>(real), 0), layer(static_cast<std::size_t>(real), 0);
  for (auto [u, v] : links) {
    out[static_cast<std::size_t>(u)].push_back(v);
    ++indegree[static_cast<std::size_t>(v)];
  }
  std::deque<int> ready;
  for (int v = 0; v < real; ++v)
    if (indegree[static_cast<std::size_t>(v)] == 0) ready.push_back(v);
  std::vector<bool> visited(static_cast<std::size_t>(real), false);
  while (!ready.empty()) {
    const int u = ready.front();
    ready.pop_front();
    visited[static_cast<std::size_t>(u)] = true;
    for (int v : out[static_cast<std::size_t>(u)]) {
      layer[static_cast<std::size_t>(v)] = std::max(layer[static_cast<std::size_t>(v)], layer[static_cast<std::size_t>(u)] + 1);
      if (--indegree[static_cast<std::size_t>(v)] == 0) ready.push_back(v);
    }
  }
  for (int v = 0; v < real; ++v)
    if (!visited[static_cast<std::size_t>(v)]) layer[static_cast<std::size_t>(v)] = 0;

  // 2. Dummies along links that span layers.
  std::vector<std::vector<int>> preds(static_cast<std::size_t>(real)), succs(static_cast<std::size_t>(real));
  auto link = [&](int u, int v) {
    succs[static_cast<std::size_t>(u)].push_back(v);
    preds[static_cast<std::size_t>(v)].push_back(u);
  };
  for (auto [u, v] : links) {
    if (layer[static_cast<std::size_t>(v)] <= layer[static_cast<std::size_t>(u)]) continue;  // only a cycle's leftovers
    int previous = u;
    for (int l = layer[static_cast<std::size_t>(u)] + 1; l < layer[static_cast<std::size_t>(v)]; ++l) {
      const int dummy = static_cast<int>(layer.size());
      layer.push_back(l);
      preds.emplace_back();
      succs.emplace_back();
      link(previous, dummy);
      previous = dummy;
    }
    link(previous, v);
  }
  const int all = static_cast<int>(layer.size());
  const int layerCount = all ? *std::max_element(layer.begin(), layer.end()) + 1 : 0;

  // Initial order: breadth first from the first layer, in the boxes' order.
  std::vector<std::vector<int>> layers(static_cast<std::size_t>(layerCount));
  {
    std::vector<bool> placed(static_cast<std::size_t>(all), false);
    std::deque<int> queue;
    auto visit = [&](int v) {
      if (placed[static_cast<std::size_t>(v)]) return;
      placed[static_cast<std::size_t>(v)] = true;
      layers[static_cast<std::size_t>(layer[static_cast<std::size_t>(v)])].push_back(v);
      queue.push_back(v);
    };
    for (int v = 0; v < real; ++v) {
      if (!preds[static_cast<std::size_t>(v)].empty()) continue;
      visit(v);
      while (!queue.empty()) {
        const int u = queue.front();
        queue.pop_front();
        for (int w : succs[static_cast<std::size_t>(u)]) visit(w);
      }
    }
    for (int v = 0; v < all; ++v) visit(v);  // anything a cycle hid
  }

  // 3. Barycentre sweeps, keeping the best order seen.
  std::vector<int> pos(static_cast<std::size_t>(all), 0);
  renumber(layers, pos);
  auto best = layers;
  int bestCrossings = crossings(layers, succs, pos);
  for (int sweep = 0; sweep < kSweeps && bestCrossings > 0; ++sweep) {
    const bool down = sweep % 2 == 0;
    for (int step = 1; step < layerCount; ++step) {
      auto& row = layers[static_cast<std::size_t>(down ? step : layerCount - 1 - step)];
      std::vector<std::pair<double, int>> keyed;
      for (int v : row) {
        const auto& near = down ? preds[static_cast<std::size_t>(v)] : succs[static_cast<std::size_t>(v)];
        double key = pos[static_cast<std::size_t>(v)];
        if (!near.empty()) {
          key = 0;
          for (int w : near) key += pos[static_cast<std::size_t>(w)];
          key /= double(near.size());
        }
        keyed.push_back({key, v});
      }
      std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t i = 0; i < row.size(); ++i) row[i] = keyed[i].second;
      renumber(layers, pos);
    }
    const int c = crossings(layers, succs, pos);
    if (c < bestCrossings) bestCrossings = c, best = layers;
  }
  layers = best;

  // 4. Coordinates: columns by layer; in a column, towards the predecessors' mean, never overlapping.
  auto sizeOf = [&](int v) { return v < real ? boxes[static_cast<std::size_t>(v)].size : QSizeF(0, 0); };
  std::vector<double> columnX(static_cast<std::size_t>(layerCount), 0.0);
  for (int l = 0, x = 0; l < layerCount; ++l) {
    columnX[static_cast<std::size_t>(l)] = x;
    double widest = 0;
    for (int v : layers[static_cast<std::size_t>(l)]) widest = std::max(widest, sizeOf(v).width());
    x += int(widest + options.columnGap);
  }
  std::vector<double> top(static_cast<std::size_t>(all), 0.0);
  auto centre = [&](int v) { return top[static_cast<std::size_t>(v)] + sizeOf(v).height() / 2; };
  for (int l = 0; l < layerCount; ++l) {
    const auto& row = layers[static_cast<std::size_t>(l)];
    double cursor = -1e18, offsetSum = 0;
    std::vector<double> wanted(row.size());
    for (std::size_t i = 0; i < row.size(); ++i) {
      const int v = row[i];
      const auto& p = preds[static_cast<std::size_t>(v)];
      double want = cursor > -1e17 ? cursor : 0.0;
      if (l > 0 && !p.empty()) {
        want = 0;
        for (int w : p) want += centre(w);
        want = want / double(p.size()) - sizeOf(v).height() / 2;
      }
      wanted[i] = want;
      top[static_cast<std::size_t>(v)] = cursor > -1e17 ? std::max(want, cursor) : want;
      const double gap = v < real ? options.rowGap : options.rowGap / 3;
      cursor = top[static_cast<std::size_t>(v)] + sizeOf(v).height() + gap;
      offsetSum += want - top[static_cast<std::size_t>(v)];
    }
    // The pushes only go down: move the whole column back up by their mean (separations stay).
    if (!row.empty())
      for (int v : row) top[static_cast<std::size_t>(v)] += offsetSum / double(row.size());
  }
  std::map<std::string, QPointF> at;
  for (int v = 0; v < real; ++v)
    at[boxes[static_cast<std::size_t>(v)].id] = QPointF(columnX[static_cast<std::size_t>(layer[static_cast<std::size_t>(v)])], top[static_cast<std::size_t>(v)]);
  return at;
}

}  // namespace skg
