// Photometric stereo on the real DiLiGenT objects (../shared/data/diligent).
#include <gtest/gtest.h>

#include "capture/PhotoSetLoader.h"
#include "capture/PhotometricStereo.h"
#include "io/ImageFile.h"
#include "support/TestPaths.h"

using namespace skg;

namespace {

struct DiligentCase {
  const char* object;
  double leastSquares96;  // data/README.md, "measured on these 8-bit crops"
};
const DiligentCase kCases[] = {{"ballPNG", 4.41}, {"catPNG", 8.76}, {"pot1PNG", 9.83}, {"readingPNG", 20.55}};

cv::Mat groundTruth(const std::filesystem::path& dir) { return readImageFile(dir / "normal_gt.exr", ColorSpace::Linear); }

// The paper's set-up: 8 lights in a ring. DiLiGenT's lights lie on a grid of
// directions; take the 8 at the largest common elevation spread around the view axis.
std::shared_ptr<PhotoSetValue> ringOf8(const PhotoSetValue& all) {
  std::vector<int> chosen;
  for (int k = 0; k < 8; ++k) {
    const double az = 2 * CV_PI * k / 8;
    const glm::vec3 want(std::cos(az) * 0.5f, std::sin(az) * 0.5f, 0.866f);
    int best = -1;
    float bestDot = -2;
    for (int i = 0; i < static_cast<int>(all.lights().size()); ++i) {
      const float d = glm::dot(glm::normalize(want), all.lights()[i].direction);
      if (d > bestDot && std::find(chosen.begin(), chosen.end(), i) == chosen.end()) {
        bestDot = d;
        best = i;
      }
    }
    chosen.push_back(best);
  }
  std::vector<cv::Mat> images;
  std::vector<PhotoLight> lights;
  for (int i : chosen) {
    images.push_back(all.images()[i]);
    lights.push_back(all.lights()[i]);
  }
  return std::make_shared<PhotoSetValue>(images, lights, all.mask());
}

}  // namespace

// Targets of issue #17: with 96 lights the robust mean over the four is at
// most 6.5 degrees (the best classic method on them, Shi et al. 2014, averages
// 7.00); with the paper's ring of 8 it is at least 20 % below least squares;
// and it beats least squares on every object in both set-ups. The ablation
// rows (Lambert's law, no regularisation) say what each part contributes.
TEST(Diligent, LeastSquaresReproducesTheBenchmarkAndRobustBeatsIt) {
  SKG_REQUIRE_SHARED_DATA("diligent");
  RobustOptions lambertian;
  lambertian.falloffExponent = 1.0;
  lambertian.regularizeUnreliable = false;
  RobustOptions falloffOnly;
  falloffOnly.regularizeUnreliable = false;
  double sumLs = 0, sumRobust = 0, sumLs8 = 0, sumRobust8 = 0;
  for (const auto& c : kCases) {
    const auto dir = test::sharedData() / "diligent" / c.object;
    const auto photos = loadPhotoSet(dir, PhotoSetOptions{});
    const cv::Mat gt = groundTruth(dir);
    const auto ring = ringOf8(*photos);
    const auto error = [&](const PhotometricResult& r) { return meanAngularErrorDeg(r.normals, gt, photos->mask()); };
    const double ls = error(solveLeastSquares(*photos));
    const PhotometricResult r96 = solveRobust(*photos);
    const double robust = error(r96);
    const double ls8 = error(solveLeastSquares(*ring));
    const PhotometricResult r8 = solveRobust(*ring);
    const double robust8 = error(r8);
    // Pixels the ring cannot solve are filled from their neighbours, never left flat.
    const double filled8 = 100.0 * r8.filled / std::max(1, cv::countNonZero(photos->mask()));
    EXPECT_EQ(cv::countNonZero((r8.confidence == 0.0f) & photos->mask()), r8.filled) << c.object << ": the filled pixels are flagged";
    const double inside = std::max(1, cv::countNonZero(photos->mask()));
    std::printf("%-11s 96 lights: least squares %5.2f (table %5.2f)  robust %5.2f  [Lambert %5.2f, fall-off only %5.2f; gamma %.3f, %4.1f %% regularised]\n",
                c.object, ls, c.leastSquares96, robust, error(solveRobust(*photos, lambertian)), error(solveRobust(*photos, falloffOnly)),
                r96.falloffExponent, 100.0 * r96.regularized / inside);
    std::printf("%-11s  8 lights: least squares %5.2f                 robust %5.2f  [Lambert %5.2f, fall-off only %5.2f; gamma %.3f, %4.1f %% regularised, %.2f %% filled]\n",
                "", ls8, robust8, error(solveRobust(*ring, lambertian)), error(solveRobust(*ring, falloffOnly)), r8.falloffExponent,
                100.0 * r8.regularized / inside, filled8);
    EXPECT_NEAR(ls, c.leastSquares96, 0.05) << c.object;
    EXPECT_LT(robust, ls) << c.object;
    EXPECT_LT(robust8, ls8) << c.object;
    sumLs += ls;
    sumRobust += robust;
    sumLs8 += ls8;
    sumRobust8 += robust8;
  }
  std::printf("mean        96 lights: least squares %5.2f  robust %5.2f (%.0f %% better) | 8 lights %5.2f -> %5.2f (%.0f %% better)\n", sumLs / 4,
              sumRobust / 4, 100 * (1 - sumRobust / sumLs), sumLs8 / 4, sumRobust8 / 4, 100 * (1 - sumRobust8 / sumLs8));
  EXPECT_LE(sumRobust / 4, 6.5) << "96 lights: the mean over the four must beat Shi et al. 2014's 7.00 degrees";
  EXPECT_LE(sumRobust8, 0.8 * sumLs8) << "the ring of 8: at least 20 % below least squares";
}
