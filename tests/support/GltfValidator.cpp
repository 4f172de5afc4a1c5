#include "GltfValidator.h"

#include <nlohmann/json.hpp>

#include "TestPaths.h"

namespace skg::test {

std::optional<ValidatorReport> validateGltf(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  const fs::path script = fixtures().parent_path().parent_path() / "tools/npm/validate-gltf.js";
  if (!fs::exists(script.parent_path() / "node_modules/gltf-validator")) return std::nullopt;
  const CommandResult r = runCommand("node '" + script.string() + "' '" + file.string() + "' 2>&1");
  if (r.exitCode == 127) return std::nullopt;
  const auto doc = nlohmann::json::parse(r.output, nullptr, false);
  if (r.exitCode != 0 || doc.is_discarded() || !doc.is_object()) {
    ADD_FAILURE() << "the validator did not run on " << file << ": " << r.output;
    return ValidatorReport{};
  }
  ValidatorReport v{doc.value("errors", -1), doc.value("warnings", -1), doc.value("infos", -1), {}};
  for (const auto& m : doc["messages"]) v.messages += "  " + m.get<std::string>() + "\n";
  return v;
}

}  // namespace skg::test
