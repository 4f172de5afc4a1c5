// PhotoSet, VirtualMold, PhotometricStereo and Flatten against ground truth.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/Flatten.h"
#include "capture/LightRig.h"
#include "capture/PhotoSetLoader.h"
#include "capture/NormalInpainting.h"
#include "capture/PhotometricStereo.h"
#include "capture/VirtualMold.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

using namespace skg;
using nlohmann::json;

namespace {

struct Mold {
  cv::Mat height, normals;
  std::shared_ptr<PhotoSetValue> photos;
};

Mold makeMold(SkinRegion region, double curvature, MoldLighting lighting = {}, int lights = 8, int size = 192) {
  MoldOptions o;
  o.region = region;
  o.size = size;
  o.curvatureDeg = curvature;
  o.seed = 7;
  Mold m;
  m.height = moldHeight(o);
  m.normals = normalsFromHeight(m.height);
  TurntableRig rig;
  rig.count = lights;
  lighting.directions = turntableDirections(rig);
  auto images = photographMold(m.height, m.normals, lighting);
  std::vector<PhotoLight> ls;
  for (const auto& d : lighting.directions) ls.push_back(PhotoLight{d, glm::vec3(1), false, {}, "virtual"});
  m.photos = std::make_shared<PhotoSetValue>(images, ls);
  return m;
}

// Writes gray images and a lights.json; returns the json path.
std::filesystem::path writeCapture(const std::filesystem::path& dir, const std::vector<cv::Mat>& images, const json& lights) {
  json doc = {{"lights", json::array()}, {"color_space", "linear"}};
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string name = "photo_" + std::to_string(i) + ".exr";
    writeImageFile(dir / name, images[i], ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, true});
    json l = lights[i];
    l["image"] = name;
    doc["lights"].push_back(l);
  }
  std::ofstream(dir / "lights.json") << doc.dump(2);
  return dir / "lights.json";
}

std::string loadError(const std::filesystem::path& p, PhotoSetOptions o = {}) {
  try {
    loadPhotoSet(p, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

cv::Mat flatPlanePhoto(cv::Size size, const std::function<float(int, int)>& shade) {
  cv::Mat img(size, CV_32FC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) img.at<float>(y, x) = shade(x, y);
  return img;
}

}  // namespace

TEST(VirtualMold, NoiselessLambertianLeastSquaresIsWithinHalfADegree) {
  for (const std::string& name : skinRegionNames()) {
    const Mold m = makeMold(skinRegionFromName(name), 12.0);
    const PhotometricResult r = solveLeastSquares(*m.photos);
    const double err = meanAngularErrorDeg(r.normals, m.normals, {});
    EXPECT_LE(err, 0.5) << name;
    EXPECT_NEAR(cv::mean(r.albedo)[0], 0.8, 0.01) << name;
  }
}

TEST(VirtualMold, SameSeedSameMoldAndRegionsDiffer) {
  MoldOptions o;
  o.size = 64;
  EXPECT_EQ(cv::norm(moldHeight(o), moldHeight(o), cv::NORM_INF), 0.0);
  MoldOptions other = o;
  other.seed = 2;
  EXPECT_GT(cv::norm(moldHeight(o), moldHeight(other), cv::NORM_INF), 0.1);
  other = o;
  other.region = SkinRegion::Nose;
  EXPECT_GT(cv::norm(moldHeight(o), moldHeight(other), cv::NORM_INF), 0.1);
}

TEST(VirtualMold, LooksLikeSkinNotATestPattern) {
  // Pores (compact steep pits, not furrow segments) are far denser on the nose
  // than on the cheek, and the forehead's relief is anisotropic (horizontal
  // furrows: slopes mostly in y).
  auto poresPer1000 = [](const cv::Mat& n) {
    cv::Mat z;
    cv::extractChannel(n, z, 2);
    cv::Mat steep = z < 0.93;
    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats(steep, labels, stats, centroids, 8);
    int blobs = 0;
    for (int i = 1; i < count; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
      const bool compact = std::max(w, h) <= 2 * std::min(w, h) && area >= w * h / 2;
      if (area >= 3 && compact) ++blobs;
    }
    return 1000.0 * blobs / double(n.total());
  };
  const Mold nose = makeMold(SkinRegion::Nose, 0), cheek = makeMold(SkinRegion::Cheek, 0), fore = makeMold(SkinRegion::Forehead, 0);
  EXPECT_GT(poresPer1000(nose.normals), 2.0 * poresPer1000(cheek.normals));
  cv::Mat gx, gy;
  cv::Sobel(fore.height, gx, CV_32F, 1, 0);
  cv::Sobel(fore.height, gy, CV_32F, 0, 1);
  EXPECT_GT(cv::norm(gy), 1.3 * cv::norm(gx)) << "forehead furrows run horizontally";
}

TEST(Flatten, CurvedMoldRecoversTheDetailOnlyNormalsWithinTwoDegrees) {
  for (const std::string& name : skinRegionNames()) {
    const Mold curved = makeMold(skinRegionFromName(name), 20.0, {}, 8, 256);
    const Mold flat = makeMold(skinRegionFromName(name), 0.0, {}, 8, 256);
    const cv::Mat recovered = solveLeastSquares(*curved.photos).normals;
    const double before = meanAngularErrorDeg(recovered, flat.normals, {});
    const double after = meanAngularErrorDeg(flattenNormals(recovered, {}, 50), flat.normals, {});
    EXPECT_LE(after, 2.0) << name;
    EXPECT_GT(before, 5.0) << name << ": the curvature should be visible before flattening";
  }
}

TEST(Flatten, TiltedPlaneBecomesFlatEverywhereIncludingBorders) {
  const cv::Vec3f tilt = cv::normalize(cv::Vec3f(0.3f, -0.2f, 0.9f));
  const cv::Mat n(40, 60, CV_32FC3, cv::Scalar(tilt[0], tilt[1], tilt[2]));
  const cv::Mat out = flattenNormals(n, {}, 25);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) ASSERT_NEAR(out.at<cv::Vec3f>(y, x)[2], 1.0f, 1e-5f) << x << "," << y;
  // rotateMeanToZ is a rotation: lengths and angles are kept.
  const cv::Vec3f a = cv::normalize(cv::Vec3f(0.1f, 0.5f, 0.8f));
  EXPECT_NEAR(cv::norm(rotateMeanToZ(tilt, a)), 1.0, 1e-6);
  EXPECT_NEAR(rotateMeanToZ(tilt, a).dot(rotateMeanToZ(tilt, tilt)), a.dot(tilt), 1e-6);
}

TEST(Flatten, MaskedPixelsDoNotLeakIntoTheMean) {
  cv::Mat n(30, 30, CV_32FC3, cv::Scalar(0, 0, 1));
  cv::Mat mask(30, 30, CV_8UC1, cv::Scalar(255));
  n(cv::Rect(0, 0, 10, 30)).setTo(cv::Scalar(0.8, 0, 0.6));  // garbage outside the object
  mask(cv::Rect(0, 0, 10, 30)).setTo(0);
  const cv::Mat out = flattenNormals(n, mask, 15);
  EXPECT_NEAR(out.at<cv::Vec3f>(15, 11)[2], 1.0f, 1e-6f) << "a pixel beside the masked area is unchanged";
  EXPECT_EQ(out.at<cv::Vec3f>(15, 2), cv::Vec3f(0, 0, 1)) << "outside the mask: (0, 0, 1)";
}

// Issue #17: on synthetic molds with highlights, cast shadows and noise the
// robust solve stays at least 40 % below least squares, with the paper's 8
// lights and with 12. (Its Blinn-Phong lobe is broad, so the calibrated
// fall-off exponent absorbs part of it and comes out above 1; the held-out
// prediction still picks what explains the photographs best, and the
// normals are better for it than under Lambert's law, which is printed.)
TEST(PhotometricStereo, RobustBeatsLeastSquaresOnShadowsAndHighlights) {
  for (const int lights : {8, 12}) {
    MoldLighting l;
    l.specular = 0.5;
    l.shininess = 30;
    l.castShadows = true;
    l.noise = 0.005;
    l.bits = 8;
    const Mold m = makeMold(SkinRegion::Nose, 10.0, l, lights);
    const double ls = meanAngularErrorDeg(solveLeastSquares(*m.photos).normals, m.normals, {});
    const PhotometricResult robust = solveRobust(*m.photos);
    const double rb = meanAngularErrorDeg(robust.normals, m.normals, robust.mask);
    RobustOptions lambert;
    lambert.falloffExponent = 1.0;
    std::printf("VirtualMold nose, %2d lights: least squares %.2f, robust %.2f (%.0f %% below; gamma %.3f, %d regularised; Lambert %.2f)\n", lights, ls, rb,
                100 * (1 - rb / ls), robust.falloffExponent, robust.regularized, meanAngularErrorDeg(solveRobust(*m.photos, lambert).normals, m.normals, {}));
    EXPECT_LE(rb, 0.6 * ls) << lights << " lights: least squares " << ls << ", robust " << rb;
  }
}

// A hemisphere whose diffuse falls off as (n.l)^gamma under the paper's ring
// of 8 lights: the calibration recovers gamma, and fitting it recovers the
// normals that Lambert's law gets wrong.
TEST(PhotometricStereo, TheCalibratedFalloffExponentIsTheSurfaces) {
  const int size = 96;
  cv::Mat normals(size, size, CV_32FC3), mask(size, size, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float u = (x + 0.5f) / size * 2 - 1, v = 1 - (y + 0.5f) / size * 2, r2 = u * u + v * v;
      if (r2 > 0.81f) continue;  // up to 64 degrees of tilt
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(u, v, std::sqrt(1 - r2));
      mask.at<unsigned char>(y, x) = 255;
    }
  std::vector<PhotoLight> lights;
  for (int k = 0; k < 8; ++k) {
    const float az = 2 * float(CV_PI) * k / 8;
    lights.push_back(PhotoLight{glm::vec3(0.5f * std::cos(az), 0.5f * std::sin(az), 0.866f), glm::vec3(1), false, {}, ""});
  }
  cv::RNG rng(7);
  for (const double gamma : {1.0, 1.25}) {
    std::vector<cv::Mat> images;
    for (const PhotoLight& l : lights) {
      cv::Mat img(size, size, CV_32FC1, cv::Scalar(0));
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          if (!mask.at<unsigned char>(y, x)) continue;
          const cv::Vec3f n = normals.at<cv::Vec3f>(y, x);
          const double s = std::max(0.0, double(n[0] * l.direction.x + n[1] * l.direction.y + n[2] * l.direction.z));
          img.at<float>(y, x) = float(0.7 * std::pow(s, gamma) + rng.gaussian(0.002));
        }
      images.push_back(img);
    }
    const PhotoSetValue photos(images, lights, mask);
    const PhotometricResult r = solveRobust(photos);
    RobustOptions lambert;
    lambert.falloffExponent = 1.0;
    const double fitted = meanAngularErrorDeg(r.normals, normals, mask), lambertian = meanAngularErrorDeg(solveRobust(photos, lambert).normals, normals, mask);
    std::printf("gamma %.2f: calibrated %.3f, error %.2f deg (Lambert's law %.2f)\n", gamma, r.falloffExponent, fitted, lambertian);
    EXPECT_NEAR(r.falloffExponent, gamma, 0.05);
    EXPECT_LT(fitted, 0.5) << "gamma " << gamma;
    if (gamma > 1) {
      EXPECT_GT(lambertian, 3 * fitted) << "Lambert's law is measurably wrong on such a surface";
    }
    EXPECT_EQ(r.regularized, 0) << "a clean capture is not regularised";
  }
}

// The regulariser leaves reliable pixels exactly alone, pulls an unreliable
// one towards its neighbours in proportion to its unreliability, and follows
// the neighbours alone where the confidence is 0.
TEST(NormalInpainting, RegularisationMovesOnlyUnreliablePixels) {
  const cv::Vec3f up(0, 0, 1), tilted = cv::normalize(cv::Vec3f(0.5f, 0, 1));
  cv::Mat n(9, 9, CV_32FC3, cv::Scalar(up[0], up[1], up[2])), c(9, 9, CV_32FC1, cv::Scalar(0.99f));
  const cv::Mat region(9, 9, CV_8UC1, cv::Scalar(255));
  const cv::Point a(2, 2), b(6, 6), d(2, 6);
  for (const cv::Point p : {a, b, d}) n.at<cv::Vec3f>(p) = tilted;
  c.at<float>(a) = 0.45f;  // nearly reliable: keeps most of its own fit
  c.at<float>(b) = 0.1f;   // barely better than nothing
  c.at<float>(d) = 0.0f;   // no information
  EXPECT_EQ(regularizeUnreliable(n, c, region), 3);
  const auto tiltOf = [&](cv::Point p) { return std::acos(std::min(1.0f, n.at<cv::Vec3f>(p).dot(up))) * 180.0f / float(CV_PI); };
  const float before = std::acos(tilted.dot(up)) * 180.0f / float(CV_PI);
  EXPECT_GT(tiltOf(a), 0.9f * before);
  EXPECT_LT(tiltOf(b), 0.2f * before);
  EXPECT_LT(tiltOf(d), 1e-3f);
  EXPECT_EQ(n.at<cv::Vec3f>(3, 2), up) << "a reliable pixel is untouched";
  EXPECT_THROW(regularizeUnreliable(n, cv::Mat(9, 9, CV_8UC1), region), std::invalid_argument);
}

TEST(PhotometricStereo, PixelsWithTooFewValidSamplesAreFilledFromTheirNeighboursAndFlagged) {
  // A plane tilted 20 degrees about y; every light saturates a 3x3 block in
  // its middle and a strip along the left edge: no information there.
  const glm::vec3 tilt(std::sin(glm::radians(20.0f)), 0.0f, std::cos(glm::radians(20.0f)));
  std::vector<cv::Mat> images;
  std::vector<PhotoLight> lights;
  TurntableRig rig;
  for (const auto& d : turntableDirections(rig)) {
    cv::Mat img(16, 16, CV_32FC1, cv::Scalar(0.6f * std::max(0.0f, glm::dot(tilt, d))));
    img(cv::Rect(7, 7, 3, 3)).setTo(1.0f);
    img(cv::Rect(0, 0, 2, 16)).setTo(1.0f);
    images.push_back(img);
    lights.push_back(PhotoLight{d, glm::vec3(1), false, {}, ""});
  }
  for (const bool robust : {true, false}) {
    const PhotometricResult r = robust ? solveRobust(PhotoSetValue(images, lights)) : solveLeastSquares(PhotoSetValue(images, lights));
    if (!robust) {
      // Least squares uses the saturated samples: nothing is unsolved, the block is merely wrong.
      EXPECT_EQ(r.filled, 0);
      continue;
    }
    EXPECT_EQ(r.filled, 9 + 32) << "the block and the strip";
    EXPECT_EQ(r.mask.at<unsigned char>(8, 8), 255) << "filled pixels belong to the normal map";
    for (const cv::Point p : {cv::Point(8, 8), cv::Point(0, 5), cv::Point(1, 12)}) {
      const cv::Vec3f n = r.normals.at<cv::Vec3f>(p);
      const float angle = glm::degrees(std::acos(std::clamp(glm::dot(glm::vec3(n[0], n[1], n[2]), tilt), -1.0f, 1.0f)));
      EXPECT_LT(angle, 0.5f) << "filled from the tilted surround, not set flat (" << p << ")";
      EXPECT_EQ(r.confidence.at<float>(p), 0.0f) << "and flagged";
      EXPECT_NEAR(r.albedo.at<float>(p), 0.6f, 0.01f) << "the albedo is filled too";
    }
    EXPECT_GT(r.confidence.at<float>(3, 12), 0.99f) << "a clean solved pixel";
    EXPECT_NEAR(r.normals.at<cv::Vec3f>(3, 12)[0], tilt.x, 1e-3f);
  }
  // The confidence falls with the fit's residual relative to the albedo: 0.5 at 5 %.
  const cv::Mat residual(1, 3, CV_32FC1, cv::Scalar(0.0f)), albedo(1, 3, CV_32FC1, cv::Scalar(0.4f));
  cv::Mat res = residual.clone();
  res.at<float>(0, 1) = 0.02f;  // 5 % of 0.4
  cv::Mat solved(1, 3, CV_8UC1, cv::Scalar(255));
  solved.at<unsigned char>(0, 2) = 0;
  const cv::Mat c = fitConfidence(res, albedo, solved);
  EXPECT_FLOAT_EQ(c.at<float>(0, 0), 1.0f);
  EXPECT_NEAR(c.at<float>(0, 1), 0.5f, 1e-5f);
  EXPECT_EQ(c.at<float>(0, 2), 0.0f);
}

TEST(NormalInpainting, AHarmonicFillContinuesALinearFieldAndLeavesTheOutsideAlone) {
  // A ramp with a large hole: the fill is the ramp again (harmonic functions reproduce linear ones).
  cv::Mat image(40, 40, CV_32FC1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) image.at<float>(y, x) = 0.1f * float(x) + 0.05f * float(y);
  const cv::Mat truth = image.clone();
  cv::Mat known(40, 40, CV_8UC1, cv::Scalar(255)), region(40, 40, CV_8UC1, cv::Scalar(255));
  known(cv::Rect(10, 12, 14, 9)).setTo(0);
  image(cv::Rect(10, 12, 14, 9)).setTo(-5.0f);
  region(cv::Rect(35, 0, 5, 40)).setTo(0);  // outside: neither known nor filled
  known(cv::Rect(35, 0, 5, 40)).setTo(0);
  image(cv::Rect(35, 0, 5, 40)).setTo(7.0f);
  EXPECT_EQ(fillFromNeighbours(image, known, region, 400), 14 * 9);
  double worst = 0;
  for (int y = 12; y < 21; ++y)
    for (int x = 10; x < 24; ++x) worst = std::max(worst, double(std::abs(image.at<float>(y, x) - truth.at<float>(y, x))));
  EXPECT_LT(worst, 0.02) << "against a ramp of 0.1 a pixel";
  EXPECT_EQ(image.at<float>(5, 37), 7.0f) << "outside the region: untouched";
  // Nothing known: nothing filled.
  cv::Mat none(4, 4, CV_32FC1, cv::Scalar(3.0f));
  EXPECT_EQ(fillFromNeighbours(none, cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), cv::Mat(4, 4, CV_8UC1, cv::Scalar(255))), 0);
  EXPECT_EQ(none.at<float>(1, 1), 3.0f);
}

TEST(PhotometricStereo, RgbPhotosGiveColouredAlbedo) {
  const Mold m = makeMold(SkinRegion::Cheek, 0.0, {}, 8, 32);
  const cv::Vec3f tint(0.9f, 0.6f, 0.5f);
  std::vector<cv::Mat> rgb;
  for (const cv::Mat& g : m.photos->images()) {
    cv::Mat c;
    cv::merge(std::vector<cv::Mat>{g * tint[0], g * tint[1], g * tint[2]}, c);
    rgb.push_back(c);
  }
  const PhotoSetValue photos(rgb, m.photos->lights());
  const PhotometricResult r = solveLeastSquares(photos);
  ASSERT_EQ(r.albedo.type(), CV_32FC3);
  const cv::Scalar mean = cv::mean(r.albedo);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], 0.8 * tint[c], 0.01);
}

TEST(PhotoSet, LightsJsonWithDirectionsIntensitiesAndMask) {
  test::TempDir dir;
  const Mold m = makeMold(SkinRegion::Chin, 0.0, {}, 8, 48);
  json lights = json::array();
  std::vector<cv::Mat> scaled;
  for (std::size_t i = 0; i < m.photos->lights().size(); ++i) {
    const glm::vec3 d = m.photos->lights()[i].direction * 3.0f;  // need not be unit length
    const float intensity = 0.5f + 0.25f * i;
    lights.push_back({{"direction", {d.x, d.y, d.z}}, {"intensity", intensity}});
    scaled.push_back(m.photos->images()[i] * intensity);
  }
  const auto path = writeCapture(dir.path(), scaled, lights);
  cv::Mat mask(48, 48, CV_32FC1, cv::Scalar(1.0f));
  mask(cv::Rect(0, 0, 8, 8)).setTo(0.0f);
  writeImageFile(dir / "mask.png", mask, ImageWriteOptions{BitDepth::U8, ColorSpace::Linear, true});
  json doc = json::parse(test::readText(path));
  doc["mask"] = "mask.png";
  std::ofstream(path) << doc.dump();
  PhotoSetOptions o;
  o.clipAtOne = false;
  const auto photos = loadPhotoSet(path, o);
  ASSERT_EQ(photos->images().size(), 8u);
  EXPECT_NEAR(glm::length(photos->lights()[3].direction), 1.0f, 1e-6f);
  EXPECT_EQ(photos->mask().at<unsigned char>(2, 2), 0);
  const PhotometricResult r = solveLeastSquares(*photos);
  EXPECT_LE(meanAngularErrorDeg(r.normals, m.normals, photos->mask()), 0.5) << "intensities were divided out";
  EXPECT_EQ(r.normals.at<cv::Vec3f>(2, 2), cv::Vec3f(0, 0, 1)) << "outside the mask: (0, 0, 1)";
  EXPECT_EQ(r.albedo.at<float>(2, 2), 0.0f);
}

TEST(PhotoSet, PointLightsAreHandledPerPixel) {
  // A flat white plane (n = +z) lit by close point lights: the direction and
  // the inverse-square fall-off change across the image.
  test::TempDir dir;
  const cv::Size size(64, 64);
  const std::vector<glm::vec3> positions{{1.0f, 0.0f, 1.0f}, {-0.7f, 0.7f, 1.2f}, {-0.5f, -0.9f, 0.8f}, {0.2f, 0.3f, 1.5f}};
  std::vector<cv::Mat> images;
  json lights = json::array();
  for (const auto& p : positions) {
    PhotoLight l;
    l.isPoint = true;
    l.position = p;
    images.push_back(flatPlanePhoto(size, [&](int x, int y) {
      float fall;
      const glm::vec3 L = lightAt(l, float(x), float(y), size, &fall);
      return 0.7f * L.z * fall;
    }));
    lights.push_back({{"position", {p.x, p.y, p.z}}});
  }
  const auto photos = loadPhotoSet(writeCapture(dir.path(), images, lights), PhotoSetOptions{false, "auto", {}, {}, {}, false});
  const PhotometricResult r = solveLeastSquares(*photos);
  const cv::Mat up(size, CV_32FC3, cv::Scalar(0, 0, 1));
  EXPECT_LT(meanAngularErrorDeg(r.normals, up, {}), 0.05);
  EXPECT_NEAR(cv::mean(r.albedo)[0], 0.7, 1e-3);
  // Treating the same lights as directional gets it measurably wrong.
  std::vector<PhotoLight> directional = photos->lights();
  for (auto& l : directional) {
    l.isPoint = false;
    l.direction = glm::normalize(l.position);
  }
  const PhotometricResult naive = solveLeastSquares(PhotoSetValue(photos->images(), directional));
  EXPECT_GT(meanAngularErrorDeg(naive.normals, up, {}), 2.0);
}

TEST(PhotoSet, TurntableFolderInFileNameOrder) {
  test::TempDir dir;
  const Mold m = makeMold(SkinRegion::Cheek, 0.0, {}, 8, 40);
  for (int i = 0; i < 8; ++i)
    writeImageFile(dir / ("shot_" + std::to_string(i) + ".exr"), m.photos->images()[i],
                   ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, true});
  const auto photos = loadPhotoSet(dir.path(), PhotoSetOptions{});
  EXPECT_LE(meanAngularErrorDeg(solveLeastSquares(*photos).normals, m.normals, {}), 0.5);
  PhotoSetOptions cw;
  cw.turntable.clockwise = true;
  EXPECT_GT(meanAngularErrorDeg(solveLeastSquares(*loadPhotoSet(dir.path(), cw)).normals, m.normals, {}), 5.0)
      << "the turntable's direction matters";
  PhotoSetOptions wrong;
  wrong.turntable.count = 6;
  EXPECT_NE(loadError(dir.path(), wrong).find("8 images but the turntable has 6 lights"), std::string::npos);
}

TEST(PhotoSet, ChromeSphereCalibrationFindsTheLights) {
  // Mirror-ball images: a bright spot where the sphere's normal bisects the
  // light and the view direction.
  test::TempDir dir;
  std::filesystem::create_directories(dir / "sphere");
  const cv::Point2f centre(50.0f, 47.0f);
  const float radius = 36.0f;
  TurntableRig rig;
  rig.elevationDeg = 40;
  const auto truth = turntableDirections(rig);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const glm::vec3 h = glm::normalize(truth[i] + glm::vec3(0, 0, 1));
    const cv::Point2f spot(centre.x + h.x * radius, centre.y - h.y * radius);
    cv::Mat img(100, 100, CV_32FC1, cv::Scalar(0));
    cv::circle(img, cv::Point(50, 47), 36, cv::Scalar(0.1), -1, cv::LINE_AA);
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 100; ++x) {
        const float d2 = (x - spot.x) * (x - spot.x) + (y - spot.y) * (y - spot.y);
        img.at<float>(y, x) += std::exp(-d2 / 2.0f);
      }
    writeImageFile(dir / "sphere" / ("s" + std::to_string(i) + ".exr"), img, ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, true});
    writeImageFile(dir / ("p" + std::to_string(i) + ".exr"), cv::Mat(20, 20, CV_32FC1, cv::Scalar(0.5 * truth[i].z)),
                   ImageWriteOptions{BitDepth::Float, ColorSpace::Linear, true});
  }
  PhotoSetOptions o;
  o.chromeSphere = dir / "sphere";
  o.turntable.elevationDeg = 70;  // deliberately wrong: the sphere must override it
  const auto photos = loadPhotoSet(dir.path(), o);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double angle = std::acos(std::clamp(glm::dot(photos->lights()[i].direction, truth[i]), -1.0f, 1.0f)) * 180 / CV_PI;
    EXPECT_LT(angle, 2.0) << "light " << i;
  }
}

TEST(PhotoSet, DiligentLayoutLoads) {
  SKG_REQUIRE_SHARED_DATA("diligent/ballPNG");
  const auto photos = loadPhotoSet(test::sharedData() / "diligent" / "ballPNG", PhotoSetOptions{});
  EXPECT_EQ(photos->images().size(), 96u);
  EXPECT_FALSE(photos->mask().empty());
  EXPECT_EQ(photos->channels(), 1);
}

TEST(PhotoSet, BadInputsGetMessagesNamingTheFileOrLight) {
  test::TempDir dir;
  const Mold m = makeMold(SkinRegion::Cheek, 0.0, {}, 4, 16);
  json lights = json::array();
  for (const auto& l : m.photos->lights()) lights.push_back({{"direction", {l.direction.x, l.direction.y, l.direction.z}}});
  auto capture = [&](const std::string& name, std::vector<cv::Mat> images, json ls) {
    std::filesystem::create_directories(dir / name);
    return writeCapture(dir / name, images, ls);
  };
  const auto& imgs = m.photos->images();

  // Images of different sizes.
  {
    auto bad = imgs;
    bad[2] = cv::Mat(20, 16, CV_32FC1, cv::Scalar(0.5));
    const std::string why = loadError(capture("sizes", bad, lights));
    EXPECT_NE(why.find("photo_2.exr"), std::string::npos) << why;
    EXPECT_NE(why.find("same size"), std::string::npos) << why;
  }
  // Fewer than 3 lights.
  {
    const std::string why = loadError(capture("two", {imgs[0], imgs[1]}, json::array({lights[0], lights[1]})));
    EXPECT_NE(why.find("at least 3 lights"), std::string::npos) << why;
  }
  // Coplanar lights (all at the same elevation... and azimuth 0/180: one plane).
  {
    json flat = json::array({{{"direction", {1, 0, 1}}}, {{"direction", {-1, 0, 1}}}, {{"direction", {0.5, 0, 1}}}, {{"direction", {0, 0, 1}}}});
    const std::string why = loadError(capture("coplanar", imgs, flat));
    EXPECT_NE(why.find("coplanar or repeated"), std::string::npos) << why;
  }
  // Intensities that overflow float, vanish, or are not numbers: refused, naming the light.
  for (const json& bad : {json(1e39), json(-1.0), json(1e-39), json({1.0, 1e39, 1.0}), json("bright")}) {
    json ls = lights;
    ls[2]["intensity"] = bad;
    const std::string why = loadError(capture("intensity", imgs, ls));
    EXPECT_NE(why.find("light 2"), std::string::npos) << bad.dump() << ": " << why;
    EXPECT_NE(why.find("intensity"), std::string::npos) << bad.dump() << ": " << why;
  }
  // A direction that does not fit a float; a mask that is not a file name.
  {
    json ls = lights;
    ls[1]["direction"] = {1e39, 0, 1};
    EXPECT_NE(loadError(capture("huge", imgs, ls)).find("light 1 \"direction\"[0] is 1e+39"), std::string::npos);
    const auto p = capture("maskname", imgs, lights);
    json doc = json::parse(test::readText(p));
    doc["mask"] = 5;
    std::ofstream(p) << doc.dump();
    EXPECT_NE(loadError(p).find("\"mask\" must be a string"), std::string::npos) << loadError(p);
  }
  // Repeated lights.
  {
    json same = json::array({lights[0], lights[0], lights[0], lights[1]});
    EXPECT_NE(loadError(capture("repeated", imgs, same)).find("coplanar or repeated"), std::string::npos);
  }
  // A missing image and an unreadable one.
  {
    const auto p = capture("missing", imgs, lights);
    std::filesystem::remove(dir / "missing" / "photo_1.exr");
    const std::string why = loadError(p);
    EXPECT_NE(why.find("photo_1.exr: no such file"), std::string::npos) << why;
    std::ofstream(dir / "missing" / "photo_1.exr") << "not an image";
    EXPECT_NE(loadError(p).find("photo_1.exr"), std::string::npos);
  }
  // Light and image counts that differ (DiLiGenT layout).
  {
    std::filesystem::create_directories(dir / "dil");
    std::ofstream(dir / "dil" / "filenames.txt") << "a.png\nb.png\nc.png\n";
    std::ofstream(dir / "dil" / "light_directions.txt") << "0 0 1\n0.5 0 0.8\n";
    const std::string why = loadError(dir / "dil");
    EXPECT_NE(why.find("2 lights for 3 images"), std::string::npos) << why;
  }
  // NaN pixels.
  {
    auto bad = imgs;
    bad[3] = bad[3].clone();
    bad[3].at<float>(4, 4) = std::numeric_limits<float>::quiet_NaN();
    const std::string why = loadError(capture("nan", bad, lights));
    EXPECT_NE(why.find("photo_3.exr"), std::string::npos) << why;
    EXPECT_NE(why.find("NaN"), std::string::npos) << why;
  }
  // Nothing there at all.
  EXPECT_NE(loadError(dir / "nowhere").find("no such file or folder"), std::string::npos);
}
