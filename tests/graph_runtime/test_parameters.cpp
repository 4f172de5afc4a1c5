#include <gtest/gtest.h>

#include "graph_runtime/Errors.h"
#include "graph_runtime/Hash.h"
#include "graph_runtime/Parameter.h"

using namespace skg;
using nlohmann::json;

TEST(Parameters, FloatRangeIsEnforcedWithTheLimitInTheMessage) {
  const ParamSpec spec = ParamSpec::real("block", 50, 3, 500, "");
  EXPECT_EQ(std::get<double>(paramFromJson(spec, 12.5)), 12.5);
  try {
    paramFromJson(spec, 1.0);
    FAIL() << "accepted a value below the minimum";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("minimum 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(paramFromJson(spec, 501), ParamError);
  EXPECT_THROW(paramFromJson(spec, "12"), ParamError);
}

TEST(Parameters, IntRefusesFractions) {
  const ParamSpec spec = ParamSpec::integer("count", 8, 3, 64, "");
  EXPECT_EQ(std::get<std::int64_t>(paramFromJson(spec, 12)), 12);
  EXPECT_THROW(paramFromJson(spec, 12.5), ParamError);
  EXPECT_THROW(paramFromText(spec, "twelve"), ParamError);
  EXPECT_EQ(std::get<std::int64_t>(paramFromText(spec, "16")), 16);
}

TEST(Parameters, EnumListsItsOptionsWhenRefusing) {
  const ParamSpec spec = ParamSpec::choice("method", "least_squares", {"least_squares", "robust"}, "");
  EXPECT_EQ(std::get<std::string>(paramFromText(spec, "robust")), "robust");
  try {
    paramFromText(spec, "magic");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("least_squares, robust"), std::string::npos) << e.what();
  }
}

TEST(Parameters, BoolTextForms) {
  const ParamSpec spec = ParamSpec::boolean("tileable", false, "");
  EXPECT_TRUE(std::get<bool>(paramFromText(spec, "true")));
  EXPECT_TRUE(std::get<bool>(paramFromText(spec, "on")));
  EXPECT_FALSE(std::get<bool>(paramFromText(spec, "0")));
  EXPECT_THROW(paramFromText(spec, "maybe"), ParamError);
  EXPECT_THROW(paramFromJson(spec, 1), ParamError);
}

TEST(Parameters, VectorsAndColoursFromText) {
  const ParamSpec v2 = ParamSpec::vec2("seed_point", {0.5, 0.5}, "");
  EXPECT_EQ(std::get<glm::dvec2>(paramFromText(v2, "0.25,0.75")), glm::dvec2(0.25, 0.75));
  EXPECT_EQ(std::get<glm::dvec2>(paramFromText(v2, "[1, 2]")), glm::dvec2(1, 2));
  EXPECT_THROW(paramFromText(v2, "1,2,3"), ParamError);
  const ParamSpec c = ParamSpec::color("tint", {1, 1, 1, 1}, "");
  const glm::dvec4 rgb = std::get<glm::dvec4>(paramFromText(c, "0.5,0.25,1"));
  EXPECT_EQ(rgb, glm::dvec4(0.5, 0.25, 1, 1));
  // #808080 is sRGB mid-grey: 0.2159 linear.
  EXPECT_NEAR(std::get<glm::dvec4>(paramFromText(c, "#808080")).x, 0.2159, 1e-3);
  EXPECT_THROW(paramFromText(c, "-1,0,0"), ParamError);
}

TEST(Parameters, PointsValidateEachEntry) {
  const ParamSpec spec = ParamSpec::points("points", {}, "");
  const auto pts = std::get<std::vector<NamedPoint>>(
      paramFromJson(spec, json::parse(R"([{"name":"nose","uv":[0.5,0.4]},{"name":"chin","uv":[0.5,0.1],"weight":2}])")));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1].name, "chin");
  EXPECT_EQ(pts[1].weight, 2.0);
  try {
    paramFromJson(spec, json::parse(R"([{"name":"nose","uv":[0.5,0.4]},{"name":"chin"}])"));
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
}

TEST(Parameters, JsonRoundTripAndHashStability) {
  const std::vector<std::pair<ParamSpec, json>> cases = {
      {ParamSpec::real("f", 0, -10, 10, ""), 2.5},
      {ParamSpec::integer("i", 0, -10, 10, ""), 7},
      {ParamSpec::boolean("b", false, ""), true},
      {ParamSpec::vec3("v", {0, 0, 0}, ""), json::array({1, 2, 3})},
      {ParamSpec::color("c", {1, 1, 1, 1}, ""), json::array({0.1, 0.2, 0.3, 1.0})},
  };
  for (const auto& [spec, j] : cases) {
    const ParamValue v = paramFromJson(spec, j);
    const ParamValue back = paramFromJson(spec, paramToJson(v));
    EXPECT_EQ(v, back) << spec.name;
    Hasher h1, h2;
    hashParam(h1, v);
    hashParam(h2, back);
    EXPECT_EQ(h1.finish(), h2.finish()) << spec.name;
  }
}

TEST(Parameters, HashDistinguishesTypesWithEqualBits) {
  Hasher a, b;
  hashParam(a, ParamValue(std::int64_t(1)));
  hashParam(b, ParamValue(true));
  EXPECT_NE(a.finish(), b.finish());
}

TEST(Parameters, BytesThatAreNotUtf8AreRefusedWithAMessageThatNeverThrows) {
  // Found by fuzz_param_text: the error message dumped the offending value as
  // JSON, and the dump itself threw on invalid UTF-8, ending in terminate.
  const ParamSpec vec = ParamSpec::vec3("v", {0, 0, 0}, "");
  const ParamSpec points = ParamSpec::points("p", {}, "");
  const ParamSpec flag = ParamSpec::boolean("b", false, "");
  for (const auto& [spec, text] : std::vector<std::pair<const ParamSpec*, std::string>>{
           {&vec, "\xe5,1,2"}, {&vec, "[\"\xff\", 1, 2]"}, {&points, "[{\"name\": 5, \"uv\": \"\xe5\"}]"}, {&flag, "\xff\xfe"}}) {
    try {
      paramFromText(*spec, text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const ParamError& e) {
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
  // Text and paths may hold any bytes (file names are bytes); they are kept as given.
  const ParamSpec path = ParamSpec::file("path", "x", FileRole::Read, "");
  EXPECT_EQ(std::get<std::string>(paramFromText(path, "caf\xe9.png")), "caf\xe9.png");
}

TEST(ParamPresentation, LabelsAreReadableAndVisibilityRulesFollowTheControllingValue) {
  EXPECT_EQ(displayLabel(ParamSpec::real("curvature_deg", 1, 0, 2, "")), "Curvature (°)");
  EXPECT_EQ(displayLabel(ParamSpec::vec3("lobe0_cxy", {}, "")), "Lobe 0 Cxy");
  EXPECT_EQ(displayLabel(ParamSpec::vec3("light1_position", {}, "")), "Light 1 position");
  EXPECT_EQ(displayLabel(ParamSpec::real("diffuse_scale", 1, 0, 2, "")), "Diffuse scale");
  EXPECT_EQ(displayLabel(ParamSpec::integer("patch", 32, 8, 256, "").labelled("Patch (px)")), "Patch (px)");

  const ParamSpec search = ParamSpec::choice("search", "tsvq", {"tsvq", "exhaustive"}, "").shownWhen("method", {"wei_levoy"});
  const ParamSpec flag = ParamSpec::real("gain", 1, 0, 2, "").shownWhen("enabled", {"true"});
  ParamSet values;
  values.set("method", ParamValue(std::string("patch")));
  values.set("enabled", ParamValue(false));
  EXPECT_FALSE(paramApplies(search, values));
  EXPECT_FALSE(paramApplies(flag, values));
  values.set("method", ParamValue(std::string("wei_levoy")));
  values.set("enabled", ParamValue(true));
  EXPECT_TRUE(paramApplies(search, values));
  EXPECT_TRUE(paramApplies(flag, values));
  EXPECT_TRUE(paramApplies(ParamSpec::real("always", 1, 0, 2, ""), values));
  const nlohmann::json d = describeParamSpec(search);
  EXPECT_EQ(d["label"], "Search");
  EXPECT_EQ(d["shown_when"]["param"], "method");
}
