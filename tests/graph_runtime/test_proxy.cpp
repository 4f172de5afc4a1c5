#include <gtest/gtest.h>

#include "graph_runtime/Errors.h"
#include "graph_runtime/Proxy.h"
#include "support/TestNodes.h"

using namespace skg;

namespace {
NodeTypeInfo sizedNode() {
  NodeTypeInfo t;
  t.name = "Sized";
  t.category = "Test";
  t.outputs = {{"out", ValueType::Image, ""}};
  t.params = {ParamSpec::integer("width", 4096, 16, 16384, "").asResolution(),
              ParamSpec::real("wavelength", 256.0, 4.0, 1e4, "").asResolution(),
              ParamSpec::integer("margin", 40, 30, 100, "").asResolution(),
              ParamSpec::integer("seed", 7, 0, 100, "")};
  t.kernel = std::make_shared<FunctionKernel>([](ComputeContext&) {});
  return t;
}
}  // namespace

TEST(Proxy, ScalesOnlyResolutionParametersWithinTheirRanges) {
  NodeRegistry registry;
  registry.add(sizedNode());
  Graph g(registry);
  g.addNode("Sized", "s");
  const Graph p = proxyGraph(g, 0.25);
  EXPECT_EQ(p.node("s").params.getInt("width"), 1024);
  EXPECT_DOUBLE_EQ(p.node("s").params.getFloat("wavelength"), 64.0);
  EXPECT_EQ(p.node("s").params.getInt("margin"), 30) << "clamped to the minimum";
  EXPECT_EQ(p.node("s").params.getInt("seed"), 7) << "not a resolution";
  EXPECT_EQ(g.node("s").params.getInt("width"), 4096) << "the original is untouched";
  EXPECT_EQ(proxyGraph(g, 1.0).node("s").params.getInt("width"), 4096);
  EXPECT_EQ(scaleResolution(ParamSpec::integer("w", 1, 1, 100, ""), ParamValue(std::int64_t(10)), 0.25),
            ParamValue(std::int64_t(3)));  // 2.5 rounds away from zero
  EXPECT_THROW(proxyGraph(g, 0.0), std::invalid_argument);
  EXPECT_THROW(proxyGraph(g, 1.5), std::invalid_argument);
}
