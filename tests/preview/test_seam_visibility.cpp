// Issue #18's seam measure on the default graph's own renders: from the
// front, three-quarter and profile, the high-frequency contrast of what the
// face map adds to the render (the render less the graph's render without fine
// structure) on a band across the default head's UV seams, against the skin
// beside the band and against the cheek (preview/SeamContrast.h).
//
// The band is found by a probe render of the same view: an albedo that marks
// each island's border texels (and a patch of cheek), lit from the camera with
// no specular and no normal map, so the GPU's depth test decides which seam
// pixels are visible (an ear in front of its seam hides it).
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "AlbedoProbe.h"
#include "GLTestContext.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/HeadShape.h"
#include "mesh/TangentBake.h"
#include "mesh/UvRaster.h"
#include "mesh/UvSeams.h"
#include "preview/PreviewRenderer.h"
#include "preview/SeamContrast.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

// The seams by where they run: which charts meet there.
const char* const kSeamNames[] = {"", "behind the ears and over the crown", "under the chin", "round the ears", "up the back of the head and the nape",
                                  "up the back of the neck", "the cut under the shoulders"};
constexpr int kSeamKinds = 7;

int seamKind(HeadChart a, HeadChart b) {
  if (a > b) std::swap(a, b);
  using C = HeadChart;
  if (a == C::Face && b == C::Back) return 1;
  if (a == C::Face && b == C::Neck) return 2;
  if (b == C::EarLeft || b == C::EarRight) return 3;
  if (a == C::Back) return 4;  // back | back (its midline) or back | neck (the nape)
  if (a == C::Neck && b == C::Neck) return 5;
  return 6;
}

// Border texels of every island (within `width` texels of a texel no island
// covers) as (1, 0, kind / 8), the kind of the seam nearest them; a disc
// around the cheek landmark facing +x as (0, 0, 1); the rest of the head (0, 1, 0).
cv::Mat probeAlbedo(cv::Size size, int width) {
  const DefaultHead head = makeDefaultHeadWithCharts();
  const std::vector<SeamEdge> seams = uvSeamEdges(head.mesh);
  // Seam edges binned by a 1 cm grid, for the nearest one to each border texel.
  std::map<std::tuple<int, int, int>, std::vector<std::size_t>> bins;
  auto cell = [](const glm::dvec3& p) { return std::make_tuple(int(std::floor(p.x / 0.01)), int(std::floor(p.y / 0.01)), int(std::floor(p.z / 0.01))); };
  for (std::size_t i = 0; i < seams.size(); ++i) bins[cell(0.5 * (glm::dvec3(seams[i].a) + glm::dvec3(seams[i].b)))].push_back(i);
  auto kindNear = [&](const glm::dvec3& p) {
    double best = INFINITY;
    int kind = 6;
    const auto [cx, cy, cz] = cell(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = bins.find({cx + dx, cy + dy, cz + dz});
          if (it == bins.end()) continue;
          for (std::size_t i : it->second) {
            const double d = glm::distance(p, 0.5 * (glm::dvec3(seams[i].a) + glm::dvec3(seams[i].b)));
            if (d < best) best = d, kind = seamKind(head.triangleChart[seams[i].left], head.triangleChart[seams[i].right]);
          }
        }
    return kind;
  };
  const cv::Mat where = rasterizeSurfacePositions(head.mesh, size);
  cv::Mat covered;
  cv::extractChannel(where, covered, 3);
  covered = covered > 0.5f;
  cv::Mat outside, nearOutside;
  cv::bitwise_not(covered, outside);
  cv::dilate(outside, nearOutside, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * width + 1, 2 * width + 1)));
  cv::Mat albedo(size, CV_32FC3, cv::Scalar(0, 1, 0));
  const glm::dvec3 cheek = headLandmark("cheek", 1.0);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const cv::Vec4f p = where.at<cv::Vec4f>(y, x);
      if (p[3] < 0.5f) continue;
      const glm::dvec3 q(p[0], p[1], p[2]);
      if (nearOutside.at<uchar>(y, x))
        albedo.at<cv::Vec3f>(y, x) = cv::Vec3f(1, 0, float(kindNear(q)) / 8.0f);
      else if (glm::distance(q, cheek) < 0.012)
        albedo.at<cv::Vec3f>(y, x) = cv::Vec3f(0, 0, 1);
    }
  // Texels beyond the islands take their nearest border's code (the mip levels and the filter reach them).
  cv::Mat grown = albedo.clone();
  for (int pass = 0; pass < 8; ++pass) {
    cv::Mat next = grown.clone();
    for (int y = 1; y + 1 < size.height; ++y)
      for (int x = 1; x + 1 < size.width; ++x) {
        if (covered.at<uchar>(y, x) || next.at<cv::Vec3f>(y, x)[0] > 0) continue;
        for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)})
          if (grown.at<cv::Vec3f>(y + d.y, x + d.x)[0] > 0) next.at<cv::Vec3f>(y, x) = grown.at<cv::Vec3f>(y + d.y, x + d.x);
      }
    grown = next;
  }
  return grown;
}

// One band's figures over the realizations: band / beside, band / cheek.
struct BandRatios {
  std::vector<double> beside, cheek;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

}  // namespace

// The band's contrast is a sample of a few thousand pixels of one random
// growth of the face map: over eight realizations of the default graph (its
// four Synthesize seeds changed), one band's ratio to the skin beside it
// spread by up to 0.6 (three-quarter, round the ears: 0.90-1.21; profile, the
// nape, a band in shadow: 0.69-1.32; docs/heads.md), so one realization at
// the 1.2 limit passed or failed by the seeds' luck. A seam that shows adds
// contrast in every realization (the old two-island head's sides: 1.7 x the
// cheek). The criterion is therefore taken on the mean over the default graph
// and two reseeded growths, and each realization is held against the cheek.
TEST(SeamVisibility, TheDefaultGraphsSeamsShowNoMoreFineContrastThanTheCheek) {
  SKG_REQUIRE_GL();
  test::TempDir dir;
  const float azimuths[] = {0.0f, 35.0f, 90.0f};
  const char* views[] = {"front", "three-quarter", "profile"};
  // The default graph as it is, then its four growths reseeded.
  const std::string reseeds[] = {"", " --set grow_forehead.seed=101 --set grow_nose.seed=102 --set grow_cheek.seed=103 --set grow_chin.seed=104",
                                 " --set grow_forehead.seed=201 --set grow_nose.seed=202 --set grow_cheek.seed=203 --set grow_chin.seed=204"};
  constexpr int kRealizations = 3;

  PreviewRenderer r(test::glContext()->procLoader());
  const MeshData head = makeDefaultHead();
  r.setMesh(head, bakePaperFrames(head));
  r.setAlbedo(probeAlbedo(cv::Size(2048, 1024), 5));
  // Per view: the probe's masks (the same for every realization).
  struct Probe {
    cv::Mat headPixels, seam, cheek, ring, kind;
  };
  Probe probes[3];
  for (int v = 0; v < 3; ++v) {
    // The probe: the same camera as the graph's LafortuneView `render`.
    PreviewSettings view;
    view.camera = {azimuths[v], 6.0f, 0.52f, 35.0f, 0.048f};
    view.width = 1280, view.height = 960;
    view.samples = 1;
    const cv::Mat where = r.render(test::albedoProbe(r, view, 4.0f));
    std::vector<cv::Mat> ch;
    cv::split(where, ch);
    const cv::Mat sum = ch[0] + ch[1] + ch[2];
    Probe& p = probes[v];
    p.headPixels = sum > 0.02f;
    p.seam = p.headPixels & (ch[0] > 2.0f * ch[1]);
    p.cheek = p.headPixels & (ch[2] > 2.0f * ch[1]) & (ch[2] > 2.0f * ch[0]);
    // The skin either side of the band, under the same light and albedo.
    cv::dilate(p.seam, p.ring, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(17, 17)));
    p.ring = p.ring & ~p.seam & p.headPixels;
    p.kind = ch[2] / cv::max(ch[0], 1e-6f) * 8.0f;
  }

  std::map<std::pair<int, int>, BandRatios> ratios;  // (view, seam kind; 0 = the whole band)
  for (int k = 0; k < kRealizations; ++k)
    for (int v = 0; v < 3; ++v) {
      const Probe& p = probes[v];
      const std::string out = (dir / (std::string(views[v]) + std::to_string(k))).string();
      const std::string azimuth = std::to_string(azimuths[v]);
      const test::CommandResult res =
          test::runCommand(test::cookExecutable().string() + " " + (test::presets() / "full_face.json").string() + " --only save_render,save_render_flat --cache-dir " +
                           (dir / "cache").string() + " --output-dir " + out + " --set render.azimuth_deg=" + azimuth + " --set render_flat.azimuth_deg=" + azimuth +
                           reseeds[k]);
      ASSERT_EQ(res.exitCode, 0) << res.output;
      // What the fine structure adds to the render: the render with the face map
      // less the one without it (the 8-bit display codes), so that the head's
      // own shape (an ear's folds, the jaw's shadow) is not counted as a seam.
      const cv::Mat with = readImageFile(std::filesystem::path(out) / "head.png", ColorSpace::Linear);  // the codes / 255
      const cv::Mat without = readImageFile(std::filesystem::path(out) / "head_no_fine_structure.png", ColorSpace::Linear);
      ASSERT_EQ(with.size(), cv::Size(1280, 960));
      ASSERT_EQ(without.size(), with.size());
      cv::Mat levels;
      cv::Mat(with - without).convertTo(levels, CV_32FC3, 255.0);

      int seamPixels = 0, cheekPixels = 0, ringPixels = 0;
      const double seamContrast = highFrequencyContrast(levels, p.headPixels, p.seam, &seamPixels);
      const double cheekContrast = highFrequencyContrast(levels, p.headPixels, p.cheek, &cheekPixels);
      const double ringContrast = highFrequencyContrast(levels, p.headPixels, p.ring, &ringPixels);
      std::printf("%s, realization %d: seam band %d px, high-frequency contrast %.2f levels; the skin beside it %d px, %.2f; cheek %d px, %.2f; band / beside %.2f, "
                  "band / cheek %.2f\n",
                  views[v], k, seamPixels, seamContrast, ringPixels, ringContrast, cheekPixels, cheekContrast, seamContrast / ringContrast, seamContrast / cheekContrast);
      ASSERT_GT(cheekPixels, 300) << views[v];
      ASSERT_GT(seamPixels, 300) << views[v] << ": seams in sight";
      ratios[{v, 0}].beside.push_back(seamContrast / ringContrast);
      ratios[{v, 0}].cheek.push_back(seamContrast / cheekContrast);
      // Each seam in sight on its own.
      for (int kind = 1; kind < kSeamKinds; ++kind) {
        const cv::Mat band = p.seam & (p.kind > kind - 0.5f) & (p.kind < kind + 0.5f);
        if (cv::countNonZero(band) < 400) continue;
        cv::Mat beside;
        cv::dilate(band, beside, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(17, 17)));
        beside = beside & ~p.seam & p.headPixels;
        int n = 0, m = 0;
        const double c = highFrequencyContrast(levels, p.headPixels, band, &n), b = highFrequencyContrast(levels, p.headPixels, beside, &m);
        if (n < 300 || m < 300) continue;
        std::printf("  %s: %d px, %.2f levels; beside it %.2f; band / beside %.2f, band / cheek %.2f\n", kSeamNames[kind], n, c, b, c / b, c / cheekContrast);
        ratios[{v, kind}].beside.push_back(c / b);
        ratios[{v, kind}].cheek.push_back(c / cheekContrast);
      }
    }
  // A seam that shows adds contrast (a step in the fine structure, stretched
  // or smeared texels): the band within 20 % above the skin beside it, and
  // above the cheek. (Less is no seam: a band in shadow or under the dark
  // hair shows less of the fine structure than the lit cheek.)
  for (const auto& [key, band] : ratios) {
    const std::string what = std::string(views[key.first]) + ": " + (key.second == 0 ? "the whole band" : kSeamNames[key.second]);
    std::printf("%s over %zu realizations: band / beside %.2f, band / cheek %.2f\n", what.c_str(), band.beside.size(), mean(band.beside), mean(band.cheek));
    EXPECT_LE(mean(band.beside), 1.2) << what;
    EXPECT_LE(mean(band.cheek), 1.2) << what;
    // Each realization against the lit cheek (the issue's own measure, whose
    // denominator is a bright patch and so steadier than the skin beside a
    // band in shadow, which reached 1.54 on the nape with a synthesis variant tried).
    for (double c : band.cheek) EXPECT_LE(c, 1.3) << what << ", one realization";
  }
}
