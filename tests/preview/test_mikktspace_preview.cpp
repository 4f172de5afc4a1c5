// The preview's mikktspace basis against its paper basis: the default head's
// Figure 7 render through a texture-space detail map (paper frames) and
// through the same map converted by TangentSpaceBake (MikkTSpace frames)
// must look the same away from UV seams (issue: mean <= 1 level of 255).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "AlbedoProbe.h"
#include "GLTestContext.h"
#include "export/TangentSpaceBake.h"
#include "mesh/DefaultHead.h"
#include "mesh/TangentBake.h"
#include "preview/PreviewRenderer.h"

using namespace skg;

namespace {

// Texture-space skin-like detail: pores (dents) and two families of furrows,
// as a height field whose gradients give the normals (x along +u, y along +v).
cv::Mat detailMap(int w, int h) {
  cv::Mat height(h, w, CV_32F, cv::Scalar(0));
  cv::RNG rng(42);
  for (int i = 0; i < w * h / 180; ++i) {
    const cv::Point c(rng.uniform(0, w), rng.uniform(0, h));
    cv::circle(height, c, rng.uniform(1, 3), cv::Scalar(-1.0), cv::FILLED, cv::LINE_AA);
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      height.at<float>(y, x) += 0.35f * std::sin(0.11f * x + 0.07f * y) + 0.25f * std::sin(0.05f * x - 0.13f * y);
  cv::GaussianBlur(height, height, cv::Size(0, 0), 1.2);
  cv::Mat normals(h, w, CV_32FC3);
  const float strength = 0.9f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float dx = 0.5f * (height.at<float>(y, std::min(x + 1, w - 1)) - height.at<float>(y, std::max(x - 1, 0)));
      // Row y grows downward, v upward.
      const float dy = 0.5f * (height.at<float>(std::max(y - 1, 0), x) - height.at<float>(std::min(y + 1, h - 1), x));
      const cv::Vec3f n(-strength * dx, -strength * dy, 1.0f);
      normals.at<cv::Vec3f>(y, x) = n / std::sqrt(n.dot(n));
    }
  return normals;
}

PreviewSettings figure7() {
  PreviewSettings s;
  s.width = 640;
  s.height = 480;
  s.camera.azimuthDeg = 28.0f;
  s.camera.elevationDeg = 6.0f;
  s.camera.distance = 0.5f;
  s.output = PreviewOutput::Display;
  return s;
}

struct Difference {
  double mean = 0, p99 = 0;
  int pixels = 0;
};

Difference compare(const cv::Mat& a, const cv::Mat& b, const cv::Mat& valid) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  d = d.reshape(1, d.rows);
  std::vector<float> values;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      if (valid.at<std::uint8_t>(y, x))
        for (int c = 0; c < 3; ++c) values.push_back(255.0f * d.at<float>(y, x * 3 + c));
  Difference r;
  r.pixels = static_cast<int>(values.size() / 3);
  if (values.empty()) return r;
  double sum = 0;
  for (float v : values) sum += v;
  r.mean = sum / double(values.size());
  std::nth_element(values.begin(), values.begin() + values.size() * 99 / 100, values.end());
  r.p99 = values[values.size() * 99 / 100];
  return r;
}

}  // namespace

TEST(MikkTSpacePreview, ConvertedMapThroughMikkTSpaceBasisMatchesThePaperBasisRender) {
  SKG_REQUIRE_GL();
  const MeshData head = makeDefaultHead();
  const TangentFramesData paper = bakePaperFrames(head);
  const cv::Mat detail = detailMap(2048, 1024);
  const TangentMesh mikkMesh = withMikkTSpaceTangents(head);
  const TangentSpaceBakeResult baked = bakeTangentSpaceNormals(mikkMesh, paper, detail, {});
  MeshData split;
  const TangentFramesData mikk = bakeMikkTSpaceFrames(head, split);
  ASSERT_EQ(split.positions.size(), mikkMesh.mesh.positions.size());

  PreviewRenderer r(test::glContext()->procLoader());
  cv::Mat albedo = makeHeadAlbedo(1024, 512, 5);
  r.setAlbedo(albedo);
  const PreviewSettings s = figure7();

  r.setMesh(head, paper);
  r.setNormalMap(detail);
  const cv::Mat paperRender = r.render(s);

  r.setMesh(split, mikk);
  r.setNormalMap(baked.normals);
  const cv::Mat mikkRender = r.render(s);
  r.setNormalMap(detail);  // the unconverted map through MikkTSpace: what exporting without the bake would show
  const cv::Mat unconverted = r.render(s);

  // Where the head is, and where UV seams are: an albedo of (near seam, 1, 0)
  // lit from the camera with no specular, on the paper mesh.
  cv::Mat islands = baked.coverage == 255, outside, band;
  cv::bitwise_not(islands, outside);
  cv::dilate(outside, band, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(25, 25)));
  cv::Mat seamAlbedo(detail.size(), CV_32FC4, cv::Scalar(0, 1, 0, 1));
  seamAlbedo.setTo(cv::Scalar(1, 1, 0, 1), band);
  r.setMesh(head, paper);
  r.setAlbedo(seamAlbedo);
  const cv::Mat where = r.render(test::albedoProbe(r, s, 10.0f));
  std::vector<cv::Mat> ch;
  cv::split(where, ch);
  cv::Mat seam = ch[0] > 0.02f, headPixels = ch[1] > 0.02f;
  cv::dilate(seam, seam, cv::Mat(), cv::Point(-1, -1), 2);
  cv::Mat valid = headPixels & ~seam;

  const Difference converted = compare(paperRender, mikkRender, valid), wrong = compare(paperRender, unconverted, valid);
  std::cout << "Figure 7, default head, 640x480, " << converted.pixels << " head pixels away from seams (of "
            << cv::countNonZero(headPixels) << "): converted map mean " << converted.mean << " levels, p99 " << converted.p99
            << "; unconverted map mean " << wrong.mean << ", p99 " << wrong.p99 << "\n";
  ASSERT_GT(converted.pixels, 50000);
  EXPECT_LE(converted.mean, 0.5);
  EXPECT_LE(converted.p99, 3);
  // The criterion tells a converted map from an unconverted one (on conformal
  // UVs the two bases differ less than on stretched ones: measured 0.27 against 0.69 levels).
  EXPECT_GT(wrong.mean, 2.0 * converted.mean);
  EXPECT_GT(wrong.p99, converted.p99);
}
