#include "FarmPlan.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

namespace skg {
namespace {

// The nodes of `used` with every node after all of its inputs (Kahn's
// algorithm: no recursion on the graph's depth).
std::vector<std::string> topologicalOrder(const Graph& g, const std::set<std::string>& used) {
  std::map<std::string, int> pending;
  std::map<std::string, std::vector<std::string>> consumers;
  for (const std::string& id : used) {
    std::set<std::string> sources;
    for (const Link& l : g.node(id).inputs)
      if (used.count(l.fromNode)) sources.insert(l.fromNode);
    pending[id] = static_cast<int>(sources.size());
    for (const std::string& s : sources) consumers[s].push_back(id);
  }
  std::vector<std::string> order, ready;
  for (const auto& [id, n] : pending)
    if (n == 0) ready.push_back(id);
  std::sort(ready.rbegin(), ready.rend());
  while (!ready.empty()) {
    const std::string id = ready.back();
    ready.pop_back();
    order.push_back(id);
    for (const std::string& c : consumers[id])
      if (--pending[c] == 0) ready.push_back(c);
  }
  return order;  // Graph forbids cycles, so every node is in it
}

std::set<std::string> inputsOf(const Graph& g, const std::string& id) {
  std::set<std::string> s;
  for (const Link& l : g.node(id).inputs) s.insert(l.fromNode);
  return s;
}

std::string uniqueName(const std::string& wanted, std::set<std::string>& taken) {
  std::string name = safeName(wanted);
  for (int i = 2; !taken.insert(name).second; ++i) name = safeName(wanted) + "-" + std::to_string(i);
  return name;
}

}  // namespace

std::string safeName(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

FarmPlan planFarmCook(const Graph& g, const std::vector<std::string>& sinks) {
  const std::set<std::string> used = g.upstream(sinks);
  const std::vector<std::string> order = topologicalOrder(g, used);
  auto expensive = [&](const std::string& id) {
    const NodeTypeInfo& t = *g.node(id).type;
    return t.farmJob && !t.sink;
  };
  // A cheap node "depends on an expensive one" when one is upstream of it.
  std::set<std::string> belowExpensive;
  for (const std::string& id : order)
    for (const std::string& in : inputsOf(g, id))
      if (expensive(in) || belowExpensive.count(in)) belowExpensive.insert(id);
  // The prep job's targets: cheap nodes above every expensive node that feed one.
  std::vector<std::string> prepTargets;
  for (const std::string& id : order) {
    if (expensive(id) || belowExpensive.count(id) || g.node(id).type->sink) continue;
    bool feedsExpensive = false;
    for (const std::string& other : order)
      if (expensive(other) && inputsOf(g, other).count(id)) feedsExpensive = true;
    if (feedsExpensive) prepTargets.push_back(id);
  }

  FarmPlan plan;
  std::set<std::string> names;
  std::map<std::string, std::set<int>> feeds;  // node -> the jobs whose results computing it reads
  if (!prepTargets.empty()) {
    plan.jobs.push_back({uniqueName("prep", names), prepTargets, {}, false});
    for (const std::string& t : prepTargets) feeds[t] = {0};
  }
  for (const std::string& id : order) {
    std::set<int> reads;
    for (const std::string& in : inputsOf(g, id)) reads.insert(feeds[in].begin(), feeds[in].end());
    if (expensive(id)) {
      plan.jobs.push_back({uniqueName(id, names), {id}, std::vector<int>(reads.begin(), reads.end()), false});
      feeds[id] = {static_cast<int>(plan.jobs.size()) - 1};
    } else if (!feeds.count(id)) {
      feeds[id] = std::move(reads);
    }
  }
  std::set<int> last;
  for (const std::string& s : sinks) last.insert(feeds[s].begin(), feeds[s].end());
  plan.jobs.push_back({uniqueName("sinks", names), sinks, std::vector<int>(last.begin(), last.end()), false});
  return plan;
}

FarmPlan planWedge(const Graph& g, const std::vector<std::string>& sinks, const std::vector<std::string>& varied,
                   std::vector<WedgeVariant> variants) {
  const std::set<std::string> used = g.upstream(sinks);
  std::set<std::string> affected;
  for (const std::string& v : varied) {
    const std::set<std::string> down = g.downstream(v);
    affected.insert(down.begin(), down.end());
  }
  // What every variant reads unchanged: the common nodes that feed an affected one.
  std::vector<std::string> common;
  for (const std::string& id : topologicalOrder(g, used)) {
    if (affected.count(id) || g.node(id).type->sink) continue;
    bool feedsAffected = false;
    for (const std::string& a : affected)
      if (used.count(a) && inputsOf(g, a).count(id)) feedsAffected = true;
    if (feedsAffected) common.push_back(id);
  }
  FarmPlan plan;
  plan.variants = std::move(variants);
  if (!common.empty()) plan.jobs.push_back({"common", common, {}, false});
  FarmJob all{"variants", sinks, {}, true};
  if (!common.empty()) all.after = {0};
  plan.jobs.push_back(std::move(all));
  return plan;
}

WedgeAxis parseWedge(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("--wedge: expected NODE.PARAM=v1,v2,... or NAME=v1,v2,..., got '" + text + "'");
  WedgeAxis axis;
  const std::string lhs = text.substr(0, eq);
  const auto dot = lhs.find('.');
  if (dot == std::string::npos) axis.param = lhs;
  else if (dot == 0 || dot + 1 == lhs.size()) throw std::invalid_argument("--wedge: expected NODE.PARAM=v1,v2,..., got '" + text + "'");
  else {
    axis.node = lhs.substr(0, dot);
    axis.param = lhs.substr(dot + 1);
  }
  axis.values = splitCommaList(text.substr(eq + 1), "--wedge: an empty value in '" + text + "'");
  return axis;
}

std::vector<WedgeVariant> wedgeVariants(const std::vector<WedgeAxis>& axes) {
  std::size_t count = 1;
  for (const WedgeAxis& a : axes) {
    count *= a.values.size();
    if (count > kMaxWedgeVariants)
      throw std::invalid_argument("--wedge: more than " + std::to_string(kMaxWedgeVariants) + " variants in the cross product");
  }
  std::vector<WedgeVariant> out;
  for (std::size_t k = 0; k < count; ++k) {
    WedgeVariant v;
    std::size_t rest = k;
    std::vector<std::string> parts(axes.size());
    for (std::size_t i = axes.size(); i-- > 0;) {
      const WedgeAxis& a = axes[i];
      const std::string& value = a.values[rest % a.values.size()];
      rest /= a.values.size();
      parts[i] = (a.node.empty() ? a.param : a.node + "." + a.param) + "-" + value;
      v.overrides.push_back({a.node, a.param, value, "--wedge"});
    }
    std::reverse(v.overrides.begin(), v.overrides.end());
    for (std::size_t i = 0; i < parts.size(); ++i) v.name += (i ? "_" : "") + parts[i];
    v.name = safeName(v.name);
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace skg
