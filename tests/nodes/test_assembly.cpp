// RegionMask and CurveSpline: Voronoi regions, random-curve boundaries, and
// seams that the multiresolution spline hides.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "assembly/MultiresolutionSpline.h"
#include "assembly/Regions.h"
#include "capture/VirtualMold.h"
#include "common/Parallel.h"
#include "io/ImageFile.h"
#include "mesh/DefaultHead.h"
#include "mesh/HeadShape.h"
#include "support/TestPaths.h"
#include "synthesis/PatchSynthesis.h"
#include "synthesis/TextureMetrics.h"

using namespace skg;

namespace {

cv::Mat grown(SkinRegion r, cv::Size size, std::uint64_t seed) {
  MoldOptions o;
  o.region = r;
  o.size = 256;
  o.seed = seed;
  PatchSynthesisOptions p;
  p.width = size.width;
  p.height = size.height;
  p.seed = seed;
  return synthesizePatches(normalsFromHeight(moldHeight(o)), {}, p);
}

// Euclidean length of the boundary between regions a and b, by the coarea
// formula: the integral of |grad (G * chi_a)| near the a/b boundary (a
// staircase count of label changes would not tell a curve from a diagonal).
double pairLength(const cv::Mat& l, int a, int b) {
  cv::Mat chi, s, gx, gy;
  cv::Mat(l == a).convertTo(chi, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(chi, s, cv::Size(0, 0), 1.5);
  cv::Sobel(s, gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(s, gy, CV_32F, 0, 1, 3, 0.125);
  cv::Mat g;
  cv::magnitude(gx, gy, g);
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9));
  cv::Mat nearA, nearB;
  cv::dilate(l == a, nearA, k);
  cv::dilate(l == b, nearB, k);
  cv::Mat near;
  cv::Mat(nearA & nearB).convertTo(near, CV_32F, 1.0 / 255.0);
  return cv::sum(g.mul(near))[0];
}

// Band statistics along the boundaries relative to the interiors (at least
// 4 x band from any boundary): gradient energy of the normals after a
// Gaussian of `sigma` (1: the fine structure; 8: the coarse shading a seam
// steps in), and pore density counted by blob centroid.
struct SeamStats {
  double fineEnergy, coarseEnergy, pores;
};
SeamStats seamStats(const cv::Mat& normals, const cv::Mat& labels, int band) {
  cv::Mat boundary(labels.size(), CV_8UC1, cv::Scalar(255));
  for (int y = 0; y + 1 < labels.rows; ++y)
    for (int x = 0; x + 1 < labels.cols; ++x)
      if (labels.at<int>(y, x) != labels.at<int>(y, x + 1) || labels.at<int>(y, x) != labels.at<int>(y + 1, x)) boundary.at<unsigned char>(y, x) = 0;
  cv::Mat dist;
  cv::distanceTransform(boundary, dist, cv::DIST_L2, 3);
  const cv::Mat inBand = dist <= band, inside = dist >= 4 * band;
  auto energyRatio = [&](double sigma) {
    cv::Mat blurred, gx, gy, e = cv::Mat::zeros(normals.size(), CV_32F);
    cv::GaussianBlur(normals, blurred, cv::Size(0, 0), sigma);
    cv::Sobel(blurred, gx, CV_32F, 1, 0);
    cv::Sobel(blurred, gy, CV_32F, 0, 1);
    std::vector<cv::Mat> cx, cy;
    cv::split(gx, cx);
    cv::split(gy, cy);
    for (int c = 0; c < 3; ++c) e += cx[c].mul(cx[c]) + cy[c].mul(cy[c]);
    return cv::mean(e, inBand)[0] / cv::mean(e, inside)[0];
  };
  cv::Mat z, lab, stats, cent;
  cv::extractChannel(normals, z, 2);
  const int n = cv::connectedComponentsWithStats(z < 0.93, lab, stats, cent, 8);
  double inBandPores = 0, insidePores = 0;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < 3) continue;
    const cv::Point c(static_cast<int>(cent.at<double>(i, 0)), static_cast<int>(cent.at<double>(i, 1)));
    inBandPores += inBand.at<unsigned char>(c) != 0;
    insidePores += inside.at<unsigned char>(c) != 0;
  }
  const double pores = (inBandPores / cv::countNonZero(inBand)) / (insidePores / cv::countNonZero(inside));
  return {energyRatio(1.0), energyRatio(8.0), pores};
}

// Two maps joined along `labels`: by the multiresolution spline, or cut hard.
cv::Mat joinRegions(const cv::Mat& a, const cv::Mat& b, const cv::Mat& labels, bool spline) {
  if (spline) return multiresolutionSpline({a, b}, labels, 0);
  cv::Mat cut = b.clone();
  a.copyTo(cut, regionMask(labels, 0, 0));
  return cut;
}

}  // namespace

TEST(RegionMask, WeightedVoronoiPutsBoundariesWhereTheyBelong) {
  // Two points on a 200 x 100 map: the boundary is the bisector x = 100;
  // doubling one weight moves it to the weighted-distance balance point.
  const std::vector<NamedPoint> pts{{"left", {0.25, 0.5}, 1.0}, {"right", {0.75, 0.5}, 1.0}};
  const cv::Mat l = voronoiLabels(pts, {"left", "right"}, {200, 100}, {});
  EXPECT_EQ(l.at<int>(50, 98), 0);
  EXPECT_EQ(l.at<int>(50, 101), 1);
  std::vector<NamedPoint> weighted = pts;
  weighted[1].weight = 2.0;  // |x - 50| = |x - 150| / 2 -> x = 83.3 between them
  const cv::Mat w = voronoiLabels(weighted, {"left", "right"}, {200, 100}, {});
  EXPECT_EQ(w.at<int>(50, 81), 0);
  EXPECT_EQ(w.at<int>(50, 86), 1);
  cv::Mat used(100, 200, CV_8UC1, cv::Scalar(255));
  used(cv::Rect(0, 0, 20, 100)).setTo(0);
  EXPECT_EQ(voronoiLabels(pts, {"left", "right"}, {200, 100}, used).at<int>(50, 5), -1) << "texels the islands do not use: none";
}

TEST(RegionMask, DefaultPointsLayOutTheFaceOnTheDefaultHead) {
  const auto points = defaultRegionPoints();
  EXPECT_EQ(points.size(), 7u);
  const auto names = regionNamesOf(points);
  ASSERT_EQ(names, (std::vector<std::string>{"forehead", "nose", "cheek", "chin"}));
  const cv::Mat albedo = makeHeadAlbedo(512, 256, 1);
  cv::Mat alpha;
  cv::extractChannel(albedo, alpha, 3);
  const cv::Mat l = voronoiLabels(points, names, albedo.size(), alpha > 0.5f);
  auto labelAt = [&](const glm::dvec3& p) {
    const glm::vec2 uv = defaultHeadUvNear(p);
    return l.at<int>(static_cast<int>((1 - uv.y) * 256), static_cast<int>(uv.x * 512));
  };
  // Points on the surface: the top of the forehead, the nose's tip, a cheek's side, the chin's point.
  EXPECT_EQ(labelAt(glm::dvec3(0, 0.07, 0.08)), 0) << "forehead at the top";
  EXPECT_EQ(labelAt(glm::dvec3(0, -0.025, 0.12)), 1) << "nose in the middle";
  EXPECT_EQ(labelAt(glm::dvec3(0.065, -0.02, 0.05)), 2) << "a cheek";
  EXPECT_EQ(labelAt(glm::dvec3(-0.065, -0.02, 0.05)), 2) << "the other cheek";
  EXPECT_EQ(labelAt(glm::dvec3(0, -0.095, 0.075)), 3) << "chin at the bottom";
  EXPECT_EQ(l.at<int>(255, 511), -1) << "outside the islands";
}

TEST(RegionMask, DefaultPointsAreTheDefaultHeadsLandmarks) {
  const auto points = defaultRegionPoints();
  std::size_t i = 0;
  for (const char* name : {"forehead", "nose", "cheek", "chin"})
    for (double side : {-1.0, 1.0}) {
      if (std::string(name) == "nose" && side > 0) continue;  // one point on the mid-line
      ASSERT_LT(i, points.size());
      EXPECT_EQ(points[i].name, name);
      const glm::vec2 uv = defaultHeadUvNear(headLandmark(name, side));
      EXPECT_NEAR(points[i].position.x, uv.x, 2e-3) << name << " " << side;
      EXPECT_NEAR(points[i].position.y, uv.y, 2e-3) << name << " " << side;
      ++i;
    }
}

TEST(RegionMask, IdMapHasOneDistinctColourPerRegionOnEveryFaceTexelAndSurvivesAn8BitPng) {
  const auto points = defaultRegionPoints();
  const auto names = regionNamesOf(points);
  const cv::Mat albedo = makeHeadAlbedo(1024, 512, 1);
  cv::Mat alpha;
  cv::extractChannel(albedo, alpha, 3);
  const cv::Mat used = alpha > 0.5f, labels = voronoiLabels(points, names, albedo.size(), used);
  const cv::Mat id = regionIdImage(labels, names.size());
  test::TempDir dir;
  writeImageFile(dir / "regions_id.png", id, {BitDepth::U8});
  ImageReadInfo info;
  const cv::Mat back = readImageFile(dir / "regions_id.png", ColorSpace::Linear, &info);  // the raw 8-bit codes / 255
  EXPECT_EQ(info.fileBits, 8);
  const std::vector<cv::Vec3b> palette = regionIdPalette(names.size());
  for (std::size_t i = 0; i < palette.size(); ++i)
    for (std::size_t j = i + 1; j < palette.size(); ++j) EXPECT_NE(palette[i], palette[j]);
  std::vector<int> seen(palette.size(), 0);
  int unlabelledFaceTexels = 0, strangeColours = 0;
  for (int y = 0; y < back.rows; ++y)
    for (int x = 0; x < back.cols; ++x) {
      const cv::Vec3f f = back.at<cv::Vec3f>(y, x);
      const cv::Vec3b code(cv::saturate_cast<uchar>(f[0] * 255), cv::saturate_cast<uchar>(f[1] * 255), cv::saturate_cast<uchar>(f[2] * 255));
      const int label = labels.at<int>(y, x);
      if (used.at<uchar>(y, x) && label < 0) ++unlabelledFaceTexels;
      if (label < 0) {
        strangeColours += code != cv::Vec3b(0, 0, 0);
        continue;
      }
      strangeColours += code != palette[label];
      ++seen[label];
    }
  EXPECT_EQ(unlabelledFaceTexels, 0);
  EXPECT_EQ(strangeColours, 0) << "every texel holds exactly its region's palette colour (or black)";
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_GT(seen[i], 1000) << names[i];
  // Past the first twelve, further colours stay distinct.
  const auto many = regionIdPalette(40);
  for (std::size_t i = 0; i < many.size(); ++i)
    for (std::size_t j = i + 1; j < many.size(); ++j) EXPECT_NE(many[i], many[j]) << i << " " << j;
}

TEST(CurveSpline, EveryBoundaryBecomesALongerRandomCurveAndTheSeedDecides) {
  const auto points = defaultRegionPoints();
  const auto names = regionNamesOf(points);
  const cv::Mat straight = voronoiLabels(points, names, {2048, 1024}, {});
  const cv::Mat curved = curveLabels(straight, 5, 32, 96);
  int pairs = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const double before = pairLength(straight, a, b);
      if (before < 50) continue;  // these two regions do not touch
      const double after = pairLength(curved, a, b);
      std::printf("boundary %s/%s: Voronoi %.0f, curve %.0f texels\n", names[a].c_str(), names[b].c_str(), before, after);
      // A boundary several of the curves' wavelengths long winds; a short one
      // (the nose's sides) may only bend, but it does not vanish.
      if (before >= 4 * 96) {
        ++pairs;
        EXPECT_GT(after, 1.1 * before) << names[a] << "/" << names[b];
      } else {
        EXPECT_GT(after, 0.5 * before) << names[a] << "/" << names[b];
      }
    }
  EXPECT_GE(pairs, 2);
  EXPECT_EQ(cv::countNonZero(curveLabels(straight, 5, 32, 96) != curved), 0) << "same seed, same curves";
  EXPECT_GT(cv::countNonZero(curveLabels(straight, 6, 32, 96) != curved), 100) << "another seed, other curves";
}

TEST(CurveSpline, CurvesEvaluatedOnlyNearBoundariesEqualCurvesEvaluatedEverywhere) {
  // curveLabels skips the noise where no other region is within reach; the
  // definition (Regions.h) evaluated at every texel must agree exactly, with
  // unused texels and amplitudes from none to larger than a tile.
  const cv::Size size(700, 350);
  cv::Mat straight = voronoiLabels({{"a", {0.2, 0.5}, 1.0}, {"b", {0.5, 0.3}, 1.0}, {"c", {0.8, 0.6}, 1.0}}, {"a", "b", "c"}, size, {});
  straight(cv::Rect(0, 0, 60, size.height)).setTo(-1);
  for (double amplitude : {0.0, 7.0, 30.0, 55.0}) {
    const double f = 1.0 / 96.0;
    cv::Mat everywhere(size, CV_32SC1);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const int own = straight.at<int>(y, x);
        if (own < 0) {
          everywhere.at<int>(y, x) = -1;
          continue;
        }
        const int sx = std::clamp(static_cast<int>(std::lround(x + amplitude * curveNoise(4, x * f, y * f))), 0, size.width - 1);
        const int sy = std::clamp(static_cast<int>(std::lround(y + amplitude * curveNoise(4 + 17, x * f, y * f))), 0, size.height - 1);
        const int l = straight.at<int>(sy, sx);
        everywhere.at<int>(y, x) = l >= 0 ? l : own;
      }
    EXPECT_EQ(cv::countNonZero(curveLabels(straight, 4, amplitude, 96) != everywhere), 0) << "amplitude " << amplitude;
  }
}

TEST(CurveSpline, TheSplineHidesTheSeamThatAHardCutShows) {
  // Two skins of one kind along a curved boundary, the second with a 4 degree
  // residual tilt (as captures have). Stated metric: statistics in a band of
  // +-6 texels along a boundary relative to the region interiors (>= 24
  // texels from it): fine-scale gradient energy, pore density, and
  // coarse-scale (sigma 8) gradient energy, the step in shading a seam shows.
  // Along the boundary as placed (the straight Voronoi edge, where a seam
  // would be seen as a line): fine energy within 15 % of 1, pores within
  // 35 %, coarse energy at most 0.9 of a straight-line spline's and of a hard
  // cut's (on the curve or on the line). Along the curve itself: coarse
  // energy at most 0.8 of the hard cut's there.
  const cv::Size size(768, 384);
  const cv::Mat a = grown(SkinRegion::Nose, size, 1);
  cv::Mat b = grown(SkinRegion::Nose, size, 2);
  const float t = 4.0f * 3.14159265f / 180.0f;
  forEachPixel<cv::Vec3f>(b, [t](cv::Vec3f& n) { n = cv::Vec3f(n[0] * std::cos(t) + n[2] * std::sin(t), n[1], -n[0] * std::sin(t) + n[2] * std::cos(t)); });
  const cv::Mat straight = voronoiLabels({{"a", {0.3, 0.5}, 1.0}, {"b", {0.7, 0.5}, 1.0}}, {"a", "b"}, size, {});
  const cv::Mat labels = curveLabels(straight, 9, 30, 128);
  auto join = [&](const cv::Mat& l, bool splined) { return joinRegions(a, b, l, splined); };
  const cv::Mat spline = join(labels, true), cut = join(labels, false);
  const SeamStats placed = seamStats(spline, straight, 6);
  const SeamStats straightSpline = seamStats(join(straight, true), straight, 6);
  const SeamStats cutOnCurve = seamStats(cut, straight, 6), cutOnLine = seamStats(join(straight, false), straight, 6);
  std::printf("along the placed edge: spline fine %.3f coarse %.3f pores %.3f; straight spline coarse %.3f; cut on the curve %.3f, on the line %.3f\n",
              placed.fineEnergy, placed.coarseEnergy, placed.pores, straightSpline.coarseEnergy, cutOnCurve.coarseEnergy, cutOnLine.coarseEnergy);
  EXPECT_NEAR(placed.fineEnergy, 1.0, 0.15);
  EXPECT_NEAR(placed.pores, 1.0, 0.35);
  EXPECT_LT(placed.coarseEnergy, 0.9 * straightSpline.coarseEnergy) << "a straight seam shows as a line";
  EXPECT_LT(placed.coarseEnergy, 0.9 * cutOnCurve.coarseEnergy);
  EXPECT_LT(placed.coarseEnergy, 0.9 * cutOnLine.coarseEnergy);
  const SeamStats s = seamStats(spline, labels, 6), c = seamStats(cut, labels, 6);
  std::printf("along the curve: spline fine %.3f coarse %.3f pores %.3f; hard cut fine %.3f coarse %.3f pores %.3f\n", s.fineEnergy,
              s.coarseEnergy, s.pores, c.fineEnergy, c.coarseEnergy, c.pores);
  EXPECT_NEAR(s.fineEnergy, 1.0, 0.15);
  EXPECT_NEAR(s.pores, 1.0, 0.35);
  EXPECT_LT(s.coarseEnergy, 0.8 * c.coarseEnergy) << "the hard cut steps";
  for (int y = 0; y < spline.rows; y += 17)
    for (int x = 0; x < spline.cols; x += 19) ASSERT_NEAR(cv::norm(spline.at<cv::Vec3f>(y, x)), 1.0, 1e-5);
}

TEST(CurveSpline, ACurvedSeamShowsLessThanAStraightSplineOrAHardCut) {
  // Where the regions were placed to meet (the straight Voronoi edge) is
  // where a seam would be seen as a line. Stated metric: coarse-scale
  // (sigma 8) gradient energy in a +-6-texel band along that edge, relative
  // to the region interiors; the same for every variant. Two different
  // skins (as neighbouring face regions are), the second tilted 4 degrees.
  // The curved spline must score at most 0.8 of a straight-line spline's and
  // of a hard cut's, along the curve or the line.
  const cv::Size size(768, 384);
  const float t = 4.0f * 3.14159265f / 180.0f;
  const cv::Mat straight = voronoiLabels({{"a", {0.3, 0.5}, 1.0}, {"b", {0.7, 0.5}, 1.0}}, {"a", "b"}, size, {});
  const cv::Mat curved = curveLabels(straight, 9, 30, 128);
  for (auto [ra, rb] : {std::pair{SkinRegion::Nose, SkinRegion::Cheek}, std::pair{SkinRegion::Forehead, SkinRegion::Cheek}}) {
    const cv::Mat a = grown(ra, size, 1);
    cv::Mat b = grown(rb, size, 2);
    forEachPixel<cv::Vec3f>(b, [t](cv::Vec3f& n) { n = cv::Vec3f(n[0] * std::cos(t) + n[2] * std::sin(t), n[1], -n[0] * std::sin(t) + n[2] * std::cos(t)); });
    auto join = [&](const cv::Mat& labels, bool spline) { return joinRegions(a, b, labels, spline); };
    auto seam = [&](const cv::Mat& m) { return seamStats(m, straight, 6).coarseEnergy; };
    const double curvedSpline = seam(join(curved, true)), straightSpline = seam(join(straight, true));
    const double curvedCut = seam(join(curved, false)), straightCut = seam(join(straight, false));
    std::printf("%s|%s seam along the placed edge: curved spline %.3f, straight spline %.3f, cut on the curve %.3f, cut on the line %.3f\n",
                skinRegionNames()[std::size_t(ra)].c_str(), skinRegionNames()[std::size_t(rb)].c_str(), curvedSpline, straightSpline, curvedCut, straightCut);
    EXPECT_LT(curvedSpline, 0.8 * straightSpline) << "a straight seam shows as a line";
    EXPECT_LT(curvedSpline, 0.8 * curvedCut);
    EXPECT_LT(curvedSpline, 0.8 * straightCut);
  }
}
