#include "ComputeContext.h"

#include <algorithm>

namespace skg {

std::filesystem::path resolveAgainst(const std::filesystem::path& base, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_absolute() || base.empty()) return p;
  return base / p;
}

ComputeContext::ComputeContext(const std::string& nodeId, const NodeTypeInfo& type, const ParamSet& params,
                               std::vector<ResolvedInput> inputs, const CancelToken* cancel,
                               std::function<void(double)> onProgress, std::filesystem::path baseDir,
                               OutputPolicy outputs)
    : nodeId_(nodeId), type_(type), params_(params), inputs_(std::move(inputs)), outputs_(type.outputs.size()),
      cancel_(cancel), onProgress_(std::move(onProgress)), baseDir_(std::move(baseDir)), outputPolicy_(std::move(outputs)) {}

void ComputeContext::checkCost(const CostEstimate& estimate) const {
  const std::string problem = costProblem(estimate, limits_);
  if (!problem.empty()) throw ResourceLimitError(problem);
}

ValuePtr ComputeContext::inputValue(const std::string& port) const {
  for (const ResolvedInput& in : inputs_)
    if (in.port == port) return in.value;
  if (!type_.findInput(port)) throw std::logic_error("node type " + type_.name + " has no input '" + port + "'");
  return nullptr;
}

std::vector<std::pair<std::string, ValuePtr>> ComputeContext::multiInput(const std::string& port) const {
  std::vector<std::pair<std::string, ValuePtr>> out;
  for (const ResolvedInput& in : inputs_)
    if (in.port == port) out.emplace_back(in.key, in.value);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

Hash128 ComputeContext::inputHash(const std::string& port, const std::string& key) const {
  for (const ResolvedInput& in : inputs_)
    if (in.port == port && in.key == key) return in.hash;
  throw std::logic_error("node type " + type_.name + " has no linked input '" + port + (key.empty() ? "" : "' entry '" + key) + "'");
}

void ComputeContext::setOutput(const std::string& port, ValuePtr value) {
  for (std::size_t i = 0; i < type_.outputs.size(); ++i) {
    if (type_.outputs[i].name != port) continue;
    if (!value || value->type() != type_.outputs[i].type)
      throw std::logic_error("node type " + type_.name + " output '" + port + "' set to a value of the wrong type");
    outputs_[i] = std::move(value);
    return;
  }
  throw std::logic_error("node type " + type_.name + " has no output '" + port + "'");
}

void ComputeContext::progress(double fraction) {
  checkCancelled();
  if (onProgress_) onProgress_(std::clamp(fraction, 0.0, 1.0));
}

std::filesystem::path ComputeContext::resolveInputPath(const std::string& path) const { return resolveAgainst(baseDir_, path); }

std::filesystem::path ComputeContext::resolveOutputPath(const std::string& path) const {
  try {
    return resolveSandboxedOutput(outputPolicy_, path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("output path " + std::string(e.what()));
  }
}

}  // namespace skg
