#include "TestNodes.h"

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <thread>

#include "graph_runtime/ComputeContext.h"
#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/NormalMapValue.h"

namespace skg::test {
namespace {

std::mutex gRendezvousMutex;
std::condition_variable gRendezvousCv;
int gInside = 0;
int gMaxInside = 0;

ValuePtr imageOf(const cv::Mat& m) { return std::make_shared<ImageValue>(m); }

const cv::Mat& imageIn(ComputeContext& ctx, const std::string& port) { return ctx.input<ImageValue>(port)->image(); }

NodeTypeInfo node(std::string name, std::function<void(ComputeContext&)> fn) {
  NodeTypeInfo t;
  t.name = std::move(name);
  t.category = "Test";
  t.doc = "test node";
  t.kernel = std::make_shared<FunctionKernel>([fn = std::move(fn)](ComputeContext& ctx) {
    computeLog().record(ctx.nodeId());
    fn(ctx);
  });
  return t;
}

}  // namespace

void ComputeLog::record(const std::string& n) {
  std::lock_guard lock(mutex_);
  ++counts_[n];
}
int ComputeLog::count(const std::string& n) const {
  std::lock_guard lock(mutex_);
  auto it = counts_.find(n);
  return it == counts_.end() ? 0 : it->second;
}
int ComputeLog::total() const {
  std::lock_guard lock(mutex_);
  int t = 0;
  for (const auto& [_, c] : counts_) t += c;
  return t;
}
void ComputeLog::clear() {
  std::lock_guard lock(mutex_);
  counts_.clear();
}

ComputeLog& computeLog() {
  static ComputeLog log;
  return log;
}

void resetRendezvous() {
  std::lock_guard lock(gRendezvousMutex);
  gInside = 0;
  gMaxInside = 0;
}

int maxConcurrentRendezvous() {
  std::lock_guard lock(gRendezvousMutex);
  return gMaxInside;
}

void registerTestNodes(NodeRegistry& r) {
  {
    auto t = node("Constant", [](ComputeContext& ctx) {
      const int size = static_cast<int>(ctx.params().getInt("size"));
      ctx.setOutput("out", imageOf(cv::Mat(size, size, CV_32FC1, cv::Scalar(ctx.params().getFloat("value")))));
    });
    t.outputs = {{"out", ValueType::Image, ""}};
    t.params = {ParamSpec::real("value", 1.0, -1e6, 1e6, "fill value"), ParamSpec::integer("size", 4, 1, 8192, "side")};
    r.add(std::move(t));
  }
  {
    auto t = node("Add", [](ComputeContext& ctx) {
      cv::Mat out = imageIn(ctx, "a") + imageIn(ctx, "b") + ctx.params().getFloat("offset");
      ctx.setOutput("out", imageOf(out));
    });
    t.inputs = {{"a", {ValueType::Image}, true, false, ""}, {"b", {ValueType::Image}, true, false, ""}};
    t.outputs = {{"out", ValueType::Image, ""}};
    t.params = {ParamSpec::real("offset", 0.0, -1e6, 1e6, "added")};
    r.add(std::move(t));
  }
  {
    auto t = node("Scale", [](ComputeContext& ctx) {
      ctx.setOutput("out", imageOf(imageIn(ctx, "in") * ctx.params().getFloat("gain")));
    });
    t.version = 2;
    t.upgradeParams = [](nlohmann::json& params, int from) {
      if (from == 1 && params.contains("factor")) {
        params["gain"] = params["factor"];
        params.erase("factor");
      }
    };
    t.inputs = {{"in", {ValueType::Image}, true, false, ""}};
    t.outputs = {{"out", ValueType::Image, ""}};
    t.params = {ParamSpec::real("gain", 1.0, -100.0, 100.0, "multiplier")};
    r.add(std::move(t));
  }
  {
    auto t = node("Fail", [](ComputeContext& ctx) -> void { throw std::runtime_error(ctx.params().getString("message")); });
    t.inputs = {{"in", {ValueType::Image}, false, false, ""}};
    t.outputs = {{"out", ValueType::Image, ""}};
    t.params = {ParamSpec::text("message", "deliberate failure", "what to throw")};
    r.add(std::move(t));
  }
  {
    auto t = node("Slow", [](ComputeContext& ctx) {
      const auto steps = ctx.params().getInt("steps");
      for (std::int64_t i = 0; i < steps; ++i) {
        ctx.progress(double(i) / double(steps));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      ctx.setOutput("out", imageOf(imageIn(ctx, "in").clone()));
    });
    t.inputs = {{"in", {ValueType::Image}, true, false, ""}};
    t.outputs = {{"out", ValueType::Image, ""}};
    t.params = {ParamSpec::integer("steps", 10, 1, 1000000, "10 ms steps")};
    r.add(std::move(t));
  }
  {
    auto t = node("Rendezvous", [](ComputeContext& ctx) {
      std::unique_lock lock(gRendezvousMutex);
      ++gInside;
      gMaxInside = std::max(gMaxInside, gInside);
      gRendezvousCv.notify_all();
      gRendezvousCv.wait_for(lock, std::chrono::seconds(5), [] { return gMaxInside >= 2; });
      --gInside;
      lock.unlock();
      ctx.setOutput("out", imageOf(imageIn(ctx, "in").clone()));
    });
    t.inputs = {{"in", {ValueType::Image}, true, false, ""}};
    t.outputs = {{"out", ValueType::Image, ""}};
    t.params = {ParamSpec::text("name", "", "label")};
    r.add(std::move(t));
  }
  {
    auto t = node("MakeNormals", [](ComputeContext& ctx) {
      ctx.setOutput("out", std::make_shared<NormalMapValue>(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0, 0, 1))));
    });
    t.outputs = {{"out", ValueType::NormalMap, ""}};
    r.add(std::move(t));
  }
  {
    auto t = node("Collect", [](ComputeContext& ctx) {
      cv::Mat acc;
      double w = 1.0;
      for (const auto& [key, v] : ctx.multiInput("items")) {
        const cv::Mat& m = std::static_pointer_cast<const ImageValue>(v)->image();
        acc = acc.empty() ? m * w : acc + m * w;
        w *= 10.0;
      }
      if (acc.empty()) acc = cv::Mat(1, 1, CV_32FC1, cv::Scalar(0));
      ctx.setOutput("out", imageOf(acc));
    });
    t.inputs = {{"items", {ValueType::Image}, false, true, ""}};
    t.outputs = {{"out", ValueType::Image, ""}};
    r.add(std::move(t));
  }
  {
    auto t = node("Sink", [](ComputeContext& ctx) {
      const auto path = ctx.resolveOutputPath(ctx.params().getString("path"));
      std::ofstream(path) << cv::mean(imageIn(ctx, "in"))[0] << "\n";
      ctx.recordFileWritten(path);
    });
    t.sink = true;
    t.inputs = {{"in", {ValueType::Image}, true, false, ""}};
    t.params = {ParamSpec::file("path", "sink.txt", FileRole::Write, "output")};
    r.add(std::move(t));
  }
}

}  // namespace skg::test
