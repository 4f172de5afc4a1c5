#include "Evaluator.h"

#include <algorithm>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "Bypass.h"
#include "Errors.h"
#include "GraphInstance.h"
#include "NodeHash.h"
#include "ThreadHandoff.h"

namespace skg {
namespace {

using Clock = std::chrono::steady_clock;

int outputIndex(const NodeTypeInfo& type, const std::string& port) {
  for (std::size_t i = 0; i < type.outputs.size(); ++i)
    if (type.outputs[i].name == port) return static_cast<int>(i);
  throw std::logic_error("link from unknown output '" + port + "'");  // Graph forbids this
}

struct PlanInput {
  const Link* link;
  int source;
  int output;
};

struct PlanNode {
  const GraphNode* node = nullptr;
  Hash128 hash;
  std::vector<PlanInput> inputs;
  std::vector<int> sources;    // distinct computed sources
  std::vector<int> consumers;  // distinct computed consumers
  bool needed = false;
  bool compute = false;
  bool target = false;
  int pending = 0;        // computed sources not finished yet
  int consumersLeft = 0;  // computed consumers not finished yet
  CachedResultPtr result;
  NodeStatus status;
  std::string cause;  // an upstream failure's first failing node and message
};

// Hashes every node upstream of the targets, depth first, so each node's
// hash is formed after the hashes of all its inputs. The walk keeps its own
// stack: a graph's depth is the user's (a 100,000-node chain), the thread's
// stack is not.
class Planner {
public:
  Planner(const Graph& g, const std::filesystem::path& outputDir, FingerprintMode mode)
      : graph_(g), outputDir_(outputDir), mode_(mode) {}

  int visit(const std::string& root) {
    if (auto it = index_.find(root); it != index_.end()) return it->second;
    struct Frame {
      const std::string* id;
      const GraphNode* node;
      std::size_t nextInput = 0;
    };
    std::vector<Frame> stack{{&root, &graph_.node(root)}};
    std::unordered_set<std::string_view> open{root};
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.nextInput < f.node->inputs.size()) {
        const std::string& from = f.node->inputs[f.nextInput++].fromNode;
        if (index_.count(from)) continue;
        if (!open.insert(from).second) throw GraphError("the graph has a cycle through node '" + from + "'");
        stack.push_back({&from, &graph_.node(from)});  // f is not used past this point
        continue;
      }
      add(*f.id, *f.node);
      open.erase(*f.id);
      stack.pop_back();
    }
    return index_.at(root);
  }

  std::vector<PlanNode> plan;

private:
  // A node whose inputs are all planned.
  void add(const std::string& id, const GraphNode& n) {
    std::vector<PlanInput> inputs;
    inputs.reserve(n.inputs.size());
    std::vector<InputHash> hashes;
    hashes.reserve(n.inputs.size());
    // A bypassed node reads only the inputs it passes through (the first link into each such port).
    const std::vector<std::string> through = n.bypassed ? bypassInputs(*n.type) : std::vector<std::string>{};
    std::set<std::string> taken;
    for (const Link& l : n.inputs) {
      if (n.bypassed && (std::find(through.begin(), through.end(), l.toPort) == through.end() || !taken.insert(l.toPort).second))
        continue;
      const int s = index_.at(l.fromNode);
      inputs.push_back({&l, s, outputIndex(*plan[s].node->type, l.fromPort)});
      hashes.push_back({&l, plan[s].hash});
    }
    PlanNode p;
    p.node = &n;
    p.hash = n.bypassed ? hashBypassedNode(n, hashes) : hashNode(n, hashes, graph_.baseDir, outputDir_, mode_);
    p.inputs = std::move(inputs);
    // Inner nodes of graph instances ("left/grow") with one hash are one
    // computation: two instances of a preset with equal settings cook their
    // shared part once. Top-level nodes keep their own entries (their ids
    // carry statuses the user sees).
    const bool shareable = !n.type->sink && !n.bypassed && id.find('/') != std::string::npos;
    if (shareable)
      if (const auto it = innerByHash_.find(p.hash); it != innerByHash_.end()) {
        index_.emplace(id, it->second);
        return;
      }
    index_.emplace(id, static_cast<int>(plan.size()));
    if (shareable) innerByHash_.emplace(p.hash, static_cast<int>(plan.size()));
    plan.push_back(std::move(p));
  }

  const Graph& graph_;
  const std::filesystem::path& outputDir_;
  FingerprintMode mode_;
  std::unordered_map<std::string, int> index_;
  std::unordered_map<Hash128, int, Hash128Hasher> innerByHash_;
};

std::string missingRequiredInput(const GraphNode& n) {
  for (const InputPortSpec& in : n.type->inputs) {
    if (!in.required) continue;
    const bool linked = std::any_of(n.inputs.begin(), n.inputs.end(), [&](const Link& l) { return l.toPort == in.name; });
    if (!linked) return "required input '" + in.name + "' is not connected";
  }
  return {};
}

class CookRun {
public:
  CookRun(const Graph& g, const CookOptions& o, MemoryCache& cache, DiskCache* disk, StatusBoard* board)
      : graph_(g), options_(o), cache_(cache), disk_(disk), board_(board), planner_(g, o.outputs.root, o.fingerprint), partials_(cache) {}

  CookResult run(const std::vector<std::string>& targets) {
    const auto t0 = Clock::now();
    for (const auto& t : targets) {
      if (!graph_.hasNode(t)) throw GraphError("cannot cook '" + t + "': no such node");
    }
    std::vector<int> targetIdx;
    for (const auto& t : targets) targetIdx.push_back(planner_.visit(t));
    plan_ = &planner_.plan;
    for (int i : targetIdx) (*plan_)[i].target = true;
    for (int i : targetIdx) need(i);
    if (options_.onPlanned)
      options_.onPlanned(static_cast<std::size_t>(std::count_if(plan_->begin(), plan_->end(), [](const PlanNode& p) { return p.needed; })));
    link();
    execute();

    CookResult result;
    for (PlanNode& p : *plan_) {
      if (!p.needed) continue;
      result.nodes[p.node->id] = p.status;
      if (p.status.source == ResultSource::Computed) ++result.computed;
      if (p.status.source == ResultSource::MemoryCache || p.status.source == ResultSource::DiskCache) ++result.fromCache;
      if (p.status.source == ResultSource::UpToDate) ++result.upToDate;
      if (p.status.message == "cancelled") result.cancelled = true;
    }
    result.ok = true;
    for (int i : targetIdx) {
      PlanNode& p = (*plan_)[i];
      if (p.status.state == NodeState::Clean && p.result) result.results[p.node->id] = p.result;
      else result.ok = false;
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  }

private:
  // Marks what must be computed: a node whose result is cached needs nothing upstream.
  // Marks what must compute, from the targets up until a cached result stops
  // the walk. A worklist rather than recursion: no stack depth per graph depth.
  void need(int target) {
    std::vector<int> work{target};
    while (!work.empty()) {
      const int i = work.back();
      work.pop_back();
      needOne(i, work);
    }
  }

  void needOne(int i, std::vector<int>& work) {
    PlanNode& p = (*plan_)[i];
    if (p.needed) return;
    p.needed = true;
    p.status.hash = p.hash;
    if (p.node->bypassed) {
      needBypassed(p, work);
      return;
    }
    if (const std::string missing = missingRequiredInput(*p.node); !missing.empty()) {
      finalize(p, NodeState::Error, ResultSource::None, missing);
      return;
    }
    if (p.node->type->sink && disk_ && options_.skipUpToDateSinks) {
      if (std::optional<SinkRecord> done = disk_->sinks().upToDate(p.hash)) {
        p.status.filesWritten = std::move(done->files);
        p.status.report = std::move(done->report);
        p.result = std::make_shared<CachedResult>();  // a sink has no outputs
        finalize(p, NodeState::Clean, ResultSource::UpToDate, {});
        return;
      }
    }
    if (!p.node->type->sink) {
      if (CachedResultPtr r = cache_.find(p.hash)) {
        p.result = std::move(r);
        finalize(p, NodeState::Clean, ResultSource::MemoryCache, {});
        return;
      }
      if (disk_) {
        if (CachedResultPtr r = disk_->load(p.hash)) {
          cache_.insert(p.hash, r);
          p.result = std::move(r);
          finalize(p, NodeState::Clean, ResultSource::DiskCache, {});
          return;
        }
      }
    }
    p.compute = true;
    for (const PlanInput& in : p.inputs) work.push_back(in.source);
  }

  // A bypassed sink writes nothing; any other bypassed node passes its inputs
  // through, which costs nothing, so it is never looked up in a cache.
  void needBypassed(PlanNode& p, std::vector<int>& work) {
    if (p.node->type->sink) {
      p.result = std::make_shared<CachedResult>();
      p.status.report = "bypassed: nothing written";
      finalize(p, NodeState::Clean, ResultSource::UpToDate, {});
      return;
    }
    for (const std::string& port : bypassInputs(*p.node->type))
      if (std::none_of(p.inputs.begin(), p.inputs.end(), [&](const PlanInput& in) { return in.link->toPort == port; })) {
        finalize(p, NodeState::Error, ResultSource::None, "bypassed, but input '" + port + "' (passed through) is not connected");
        return;
      }
    p.compute = true;
    for (const PlanInput& in : p.inputs) work.push_back(in.source);
  }

  // What a bypassed node's outputs are: each the value on the input passed through to it.
  void passThrough(PlanNode& p) {
    const std::vector<std::string> ports = bypassInputs(*p.node->type);
    auto result = std::make_shared<CachedResult>();
    for (std::size_t o = 0; o < ports.size(); ++o) {
      const auto in = std::find_if(p.inputs.begin(), p.inputs.end(), [&](const PlanInput& i) { return i.link->toPort == ports[o]; });
      const PlanNode& src = (*plan_)[in->source];
      const ValueType carried = src.node->type->outputs[std::size_t(in->output)].type, wanted = p.node->type->outputs[o].type;
      if (carried != wanted) {
        finalize(p, NodeState::Error, ResultSource::None,
                 "bypassed, but input '" + ports[o] + "' carries a " + std::string(valueTypeName(carried)) + " where output '" +
                     p.node->type->outputs[o].name + "' needs a " + std::string(valueTypeName(wanted)));
        return;
      }
      result->outputs.push_back(src.result->outputs[std::size_t(in->output)]);
    }
    p.result = std::move(result);
    p.status.report = "bypassed";
    finalize(p, NodeState::Clean, ResultSource::Computed, {});
  }

  void link() {
    auto& plan = *plan_;
    for (int i = 0; i < static_cast<int>(plan.size()); ++i) {
      PlanNode& p = plan[i];
      if (!p.compute) continue;
      std::set<int> sources;
      for (const PlanInput& in : p.inputs) sources.insert(in.source);
      for (int s : sources) {
        p.sources.push_back(s);
        plan[s].consumers.push_back(i);
        ++plan[s].consumersLeft;
        if (plan[s].compute) ++p.pending;
      }
    }
  }

  void execute() {
    const int threads = options_.threads > 0 ? options_.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.execute([&] {
      std::vector<int> ready;
      for (int i = 0; i < static_cast<int>(plan_->size()); ++i)
        if ((*plan_)[i].compute && (*plan_)[i].pending == 0) ready.push_back(i);
      for (int i : ready) spawn(i);
      group_.wait();
      handoffAcquire(&group_);  // every task's writes, for the results read after the cook
    });
  }

  void runNode(int i) {
    PlanNode& p = (*plan_)[i];
    std::string upstream;
    for (const PlanInput& in : p.inputs) {
      const PlanNode& s = (*plan_)[in.source];
      if (s.status.state != NodeState::Clean || !s.result) {
        upstream = "input '" + in.link->toPort + "' has no value: node '" + s.node->id + "' " +
                   (s.status.message == "cancelled" ? "was cancelled" : "failed");
        p.cause = s.cause.empty() ? s.node->id + ": " + s.status.message : s.cause;
        // Inner nodes of an instance are not on the user's canvas: say what failed inside.
        if (s.node->id.find('/') != std::string::npos && s.status.message != "cancelled") upstream += " (" + p.cause + ")";
        break;
      }
    }
    const bool cancelled = options_.cancel && options_.cancel->cancelled();
    if (cancelled) finalize(p, NodeState::Dirty, ResultSource::None, "cancelled");
    else if (!upstream.empty()) finalize(p, NodeState::Error, ResultSource::None, upstream);
    else if (p.node->bypassed) passThrough(p);
    else compute(p);
    finish(i);
  }

  void compute(PlanNode& p) {
    const GraphNode& n = *p.node;
    std::vector<ResolvedInput> inputs;
    inputs.reserve(p.inputs.size());
    for (const PlanInput& in : p.inputs) {
      const PlanNode& src = (*plan_)[in.source];
      inputs.push_back({in.link->toPort, in.link->key, src.result->outputs[in.output], valueHash(src.hash, in.output)});
    }
    NodeStatus computing;
    computing.state = NodeState::Computing;
    computing.hash = p.hash;
    if (board_) board_->set(n.id, computing);
    auto onProgress = [this, &n](double f) {
      if (board_) board_->setProgress(n.id, f);
    };
    ComputeContext ctx(n.id, *n.type, n.params, std::move(inputs), options_.cancel.get(), onProgress, graph_.baseDir,
                       options_.outputs);
    ctx.setLimits(options_.limits);
    ctx.setPartialResults(&partials_);
    const auto t0 = Clock::now();
    try {
      n.type->kernel->compute(ctx);
      for (std::size_t o = 0; o < n.type->outputs.size(); ++o)
        if (!ctx.outputs()[o]) throw std::logic_error("the node did not produce its output '" + n.type->outputs[o].name + "'");
    } catch (const CancelledError&) {
      p.status.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      finalize(p, NodeState::Dirty, ResultSource::None, "cancelled");
      return;
    } catch (const std::exception& e) {
      p.status.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      finalize(p, NodeState::Error, ResultSource::None, e.what());
      return;
    } catch (...) {
      finalize(p, NodeState::Error, ResultSource::None, "unknown exception");
      return;
    }
    p.status.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    p.status.filesWritten = ctx.filesWritten();
    p.status.report = ctx.report();
    auto result = std::make_shared<CachedResult>();
    result->outputs = ctx.outputs();
    if (!n.type->sink) {
      cache_.insert(p.hash, result);
      if (disk_) disk_->storeInBackground(p.hash, result);
    } else if (disk_) {
      disk_->sinks().record(p.hash, {p.status.filesWritten, p.status.report});
    }
    p.result = std::move(result);
    finalize(p, NodeState::Clean, ResultSource::Computed, {});
  }

  // Consumers whose last computed input this was become ready; inputs no
  // longer needed by anyone in this cook are released (the cache may keep them).
  void finish(int i) {
    std::vector<int> ready;
    {
      std::lock_guard lock(mutex_);
      PlanNode& p = (*plan_)[i];
      for (int c : p.consumers)
        if (--(*plan_)[c].pending == 0) ready.push_back(c);
      for (int s : p.sources) {
        PlanNode& src = (*plan_)[s];
        if (--src.consumersLeft == 0 && !src.target) src.result.reset();
      }
    }
    for (int c : ready) spawn(c);
  }

  // Runs node i on a TBB task (ThreadHandoff.h states the ordering TBB gives).
  void spawn(int i) {
    handoffRelease(&(*plan_)[i]);
    group_.run([this, i] {
      handoffAcquire(&(*plan_)[i]);
      runNode(i);
      handoffRelease(&group_);
    });
  }

  void finalize(PlanNode& p, NodeState state, ResultSource source, std::string message) {
    p.status.state = state;
    p.status.source = source;
    p.status.message = std::move(message);
    p.status.progress = state == NodeState::Clean ? 1.0 : 0.0;
    p.status.hash = p.hash;
    if (board_) board_->set(p.node->id, p.status);
    if (options_.onNodeDone) options_.onNodeDone(p.node->id, p.status);
  }

  // Partial results live in the memory cache under keys of their own domain.
  class CachePartials final : public PartialResults {
  public:
    explicit CachePartials(MemoryCache& cache) : cache_(cache) {}
    ValuePtr find(const Hash128& key) override {
      const CachedResultPtr r = cache_.find(domain(key));
      return r && r->outputs.size() == 1 ? r->outputs.front() : nullptr;
    }
    void store(const Hash128& key, ValuePtr value) override {
      auto r = std::make_shared<CachedResult>();
      r->outputs = {std::move(value)};
      cache_.insert(domain(key), std::move(r));
    }
    bool keeps() const override { return cache_.stats().budget > 0; }

  private:
    static Hash128 domain(const Hash128& key) {
      Hasher h;
      h.append(std::string_view("partial result"));
      h.append(key);
      return h.finish();
    }
    MemoryCache& cache_;
  };

  const Graph& graph_;
  const CookOptions& options_;
  MemoryCache& cache_;
  DiskCache* disk_;
  StatusBoard* board_;
  Planner planner_;
  std::vector<PlanNode>* plan_ = nullptr;
  std::mutex mutex_;
  tbb::task_group group_;
  CachePartials partials_;
};

}  // namespace

CookResult Evaluator::cook(const Graph& graph, const std::vector<std::string>& targets, const CookOptions& options) {
  if (hasInstances(graph)) {
    const Graph flat = flattenInstances(graph);  // GraphInstance.h: inner nodes hash and cache as any other
    CookRun run(flat, options, cache_, disk_, board_);
    return run.run(targets);
  }
  CookRun run(graph, options, cache_, disk_, board_);
  return run.run(targets);
}

Hash128 Evaluator::hashOf(const Graph& graph, const std::string& node, FingerprintMode mode,
                          const std::filesystem::path& outputRoot) const {
  const Graph flat = flattenInstances(graph);
  Planner planner(flat, outputRoot, mode);
  return planner.plan[planner.visit(node)].hash;
}

ValuePtr pullOutput(Evaluator& evaluator, const Graph& graph, const std::string& node, const std::string& port,
                    const CookOptions& options) {
  const CookResult r = evaluator.cook(graph, {node}, options);
  auto it = r.results.find(node);
  if (it == r.results.end()) {
    const auto st = r.nodes.find(node);
    throw std::runtime_error("node '" + node + "' did not cook: " + (st == r.nodes.end() ? std::string("unknown") : st->second.message));
  }
  return it->second->outputs.at(outputIndex(*graph.node(node).type, port));
}

}  // namespace skg
