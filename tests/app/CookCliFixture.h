#pragma once
// The fixture of the skingraph-cook tests: a small graph (LoadImage feeding two
// SaveImage sinks) in a temporary folder, and the real executable.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/ImageFile.h"
#include "support/TestPaths.h"

struct CookCli : ::testing::Test {
  void SetUp() override {
    cv::Mat img(16, 16, CV_32FC3);
    cv::randu(img, 0.0f, 1.0f);
    skg::writeImageFile(dir / "albedo.exr", img, skg::ImageWriteOptions{skg::BitDepth::Float, skg::ColorSpace::Linear, false});
    writeGraph("graph.json", R"({"format":"skingraph","version":2,"nodes":[
      {"id":"load","type":"LoadImage","params":{"path":"albedo.exr"}},
      {"id":"save","type":"SaveImage","params":{"path":"albedo.png"}},
      {"id":"save_exr","type":"SaveImage","params":{"path":"albedo_copy.exr"}}],
     "links":[{"from":"load.image","to":"save.image"},{"from":"load.image","to":"save_exr.image"}]})");
  }
  void writeGraph(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  skg::test::CommandResult cook(const std::string& args) {
    return skg::test::runCommand(skg::test::cookExecutable().string() + " " + args);
  }
  nlohmann::json report(const std::string& name = "report.json") { return nlohmann::json::parse(skg::test::readText(dir / name)); }
  std::string d(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  skg::test::TempDir dir;
};

