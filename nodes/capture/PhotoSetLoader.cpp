#include "PhotoSetLoader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "graph_runtime/JsonText.h"

namespace skg {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct RawLight {
  fs::path image;
  glm::vec3 direction{0, 0, 1};
  glm::vec3 intensity{1.0f};
  bool isPoint = false;
  glm::vec3 position{0.0f};
};

std::vector<std::string> readLines(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot be read");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
    if (line.find_first_not_of(" \t") != std::string::npos) lines.push_back(line);
  }
  return lines;
}

std::vector<glm::vec3> readVectors(const fs::path& p) {
  std::vector<glm::vec3> out;
  const auto lines = readLines(p);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::istringstream s(lines[i]);
    glm::vec3 v;
    if (!(s >> v.x >> v.y >> v.z) || !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw std::runtime_error(p.string() + ": line " + std::to_string(i + 1) + " is not three finite numbers");
    out.push_back(v);
  }
  return out;
}

// Light intensities are relative scales; every photograph is divided by its
// light's. Outside this range a value is a typo or an overflow (1e39 reads as
// infinity in float and would silently zero every photograph).
constexpr double kMinIntensity = 1e-6, kMaxIntensity = 1e6;
// Light positions and directions, in the mold's units: generous, but finite in float.
constexpr double kMaxCoordinate = 1e6;

std::string numberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

float numberIn(const json& j, double lo, double hi, const std::string& where) {
  if (!j.is_number()) throw std::runtime_error(where + " must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    throw std::runtime_error(where + " is " + numberText(v) + ", outside " + numberText(lo) + ".." + numberText(hi));
  return static_cast<float>(v);
}

glm::vec3 vec3From(const json& j, const std::string& where, double lo = -kMaxCoordinate, double hi = kMaxCoordinate) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw std::runtime_error(where + " must be [x, y, z]");
  return {numberIn(j[0], lo, hi, where + "[0]"), numberIn(j[1], lo, hi, where + "[1]"), numberIn(j[2], lo, hi, where + "[2]")};
}

void checkIntensity(const glm::vec3& v, const std::string& where) {
  for (int c = 0; c < 3; ++c)
    if (!(v[c] >= kMinIntensity && v[c] <= kMaxIntensity))
      throw std::runtime_error(where + ": the intensity " + numberText(v[c]) + " is outside " + numberText(kMinIntensity) + ".." +
                               numberText(kMaxIntensity) + " (a relative scale each photograph is divided by)");
}

const std::string& stringField(const json& doc, const char* key, const std::string& where) {
  if (!doc[key].is_string()) throw std::runtime_error(where + ": \"" + key + "\" must be a string");
  return doc[key].get_ref<const std::string&>();
}

std::vector<RawLight> readLightsJson(const fs::path& file, std::string& colorSpace, fs::path& mask) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  const json doc = parseJsonDocument(text.str(), file.string());
  if (!doc.is_object() || !doc.contains("lights") || !doc["lights"].is_array())
    throw std::runtime_error(file.string() + ": expected {\"lights\": [...]}");
  const fs::path dir = file.parent_path();
  if (doc.contains("mask")) mask = dir / stringField(doc, "mask", file.string());
  if (doc.contains("color_space")) {
    colorSpace = stringField(doc, "color_space", file.string());
    if (colorSpace != "linear" && colorSpace != "srgb")
      throw std::runtime_error(file.string() + ": \"color_space\" must be \"linear\" or \"srgb\"");
  }
  std::vector<RawLight> lights;
  for (std::size_t i = 0; i < doc["lights"].size(); ++i) {
    const json& l = doc["lights"][i];
    const std::string where = file.string() + ": light " + std::to_string(i);
    if (!l.is_object() || !l.contains("image") || !l["image"].is_string()) throw std::runtime_error(where + " needs \"image\"");
    if (l["image"].get<std::string>().empty()) throw std::runtime_error(where + ": \"image\" is empty");
    RawLight r;
    r.image = dir / l["image"].get<std::string>();
    if (l.contains("position")) {
      r.isPoint = true;
      r.position = vec3From(l["position"], where + " \"position\"");
      if (r.position.z <= 0.0f) throw std::runtime_error(where + ": a point light must be in front of the mold (z > 0)");
    } else if (l.contains("direction")) {
      r.direction = vec3From(l["direction"], where + " \"direction\"");
      const float len = glm::length(r.direction);
      if (!(len > 1e-6f)) throw std::runtime_error(where + ": the direction is zero");
      r.direction /= len;
    } else {
      throw std::runtime_error(where + " needs \"direction\" or \"position\"");
    }
    if (l.contains("intensity")) {
      const json& it = l["intensity"];
      if (it.is_number()) r.intensity = glm::vec3(numberIn(it, kMinIntensity, kMaxIntensity, where + " \"intensity\""));
      else r.intensity = vec3From(it, where + " \"intensity\"", kMinIntensity, kMaxIntensity);
    }
    checkIntensity(r.intensity, where);
    lights.push_back(r);
  }
  return lights;
}

std::vector<RawLight> readDiligent(const fs::path& dir) {
  const auto names = readLines(dir / "filenames.txt");
  const auto dirs = readVectors(dir / "light_directions.txt");
  std::vector<glm::vec3> intens;
  if (fs::exists(dir / "light_intensities.txt")) intens = readVectors(dir / "light_intensities.txt");
  else intens.assign(names.size(), glm::vec3(1.0f));
  if (dirs.size() != names.size())
    throw std::runtime_error((dir / "light_directions.txt").string() + ": " + std::to_string(dirs.size()) + " lights for " +
                             std::to_string(names.size()) + " images in filenames.txt");
  if (intens.size() != names.size())
    throw std::runtime_error((dir / "light_intensities.txt").string() + ": " + std::to_string(intens.size()) +
                             " intensities for " + std::to_string(names.size()) + " images in filenames.txt");
  std::vector<RawLight> lights;
  for (std::size_t i = 0; i < names.size(); ++i) {
    RawLight r;
    r.image = dir / names[i];
    const float len = glm::length(dirs[i]);
    if (!(len > 1e-6f)) throw std::runtime_error((dir / "light_directions.txt").string() + ": line " + std::to_string(i + 1) + " is zero");
    r.direction = dirs[i] / len;
    r.intensity = intens[i];
    checkIntensity(r.intensity, (dir / "light_intensities.txt").string() + ": line " + std::to_string(i + 1));
    lights.push_back(r);
  }
  return lights;
}

bool isImageFile(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const std::vector<std::string> exts{".png", ".exr", ".tif", ".tiff", ".jpg", ".jpeg", ".hdr", ".pfm", ".bmp"};
  return std::find(exts.begin(), exts.end(), e) != exts.end();
}

std::vector<fs::path> sortedImages(const fs::path& dir, const std::vector<std::string>& skipStems) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || !isImageFile(e.path())) continue;
    const std::string stem = e.path().stem().string();
    if (std::find(skipStems.begin(), skipStems.end(), stem) != skipStems.end()) continue;
    out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

ColorSpace colorSpaceOf(const std::string& s) {
  return s == "linear" ? ColorSpace::Linear : s == "srgb" ? ColorSpace::SRGB : ColorSpace::Auto;
}

cv::Mat toRgb(const cv::Mat& img) {
  if (img.channels() == 3) return img;
  std::vector<cv::Mat> p;
  cv::split(img, p);
  cv::Mat out;
  if (p.size() >= 3) cv::merge(std::vector<cv::Mat>{p[0], p[1], p[2]}, out);
  else cv::merge(std::vector<cv::Mat>{p[0], p[0], p[0]}, out);
  return out;
}

// Gray with BT.601 weights, as DiLiGenT's own least-squares baseline.
cv::Mat toGray601(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat gray;
  cv::transform(toRgb(img), gray, cv::Matx13f(0.299f, 0.587f, 0.114f));
  return gray;
}

cv::Mat readMask(const fs::path& p, cv::Size size) {
  cv::Mat m = readImageFile(p, ColorSpace::Linear);
  if (m.size() != size)
    throw std::runtime_error(p.string() + ": the mask is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                             ", the photographs " + std::to_string(size.width) + "x" + std::to_string(size.height));
  cv::Mat gray = m.channels() == 1 ? m : toGray601(m);
  cv::Mat mask;
  cv::compare(gray, 0.5, mask, cv::CMP_GT);
  return mask;
}

}  // namespace

std::vector<glm::vec3> calibrateChromeSphere(const std::vector<cv::Mat>& images, const cv::Mat& sphereMask) {
  if (images.empty()) throw std::runtime_error("chrome sphere: no images");
  cv::Point2f centre;
  float radius = 0;
  {
    cv::Mat mask = sphereMask;
    if (mask.empty()) {
      cv::Mat maxImg = toGray601(images[0]).clone();
      for (const auto& im : images) cv::max(maxImg, toGray601(im), maxImg);
      double hi;
      cv::minMaxLoc(maxImg, nullptr, &hi);
      cv::compare(maxImg, 0.02 * hi, mask, cv::CMP_GT);
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) throw std::runtime_error("chrome sphere: no sphere found in the images");
    const auto biggest = std::max_element(contours.begin(), contours.end(),
                                          [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
    cv::minEnclosingCircle(*biggest, centre, radius);
    if (radius < 4) throw std::runtime_error("chrome sphere: the sphere is too small to calibrate from");
  }
  std::vector<glm::vec3> dirs;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat g = toGray601(images[i]);
    double hi;
    cv::Point at;
    cv::minMaxLoc(g, nullptr, &hi, nullptr, &at);
    if (hi <= 0) throw std::runtime_error("chrome sphere image " + std::to_string(i) + ": no highlight");
    // Centroid of the highlight (pixels within 10 % of the peak) for sub-pixel accuracy.
    double sx = 0, sy = 0, sw = 0;
    for (int y = 0; y < g.rows; ++y)
      for (int x = 0; x < g.cols; ++x) {
        const float v = g.at<float>(y, x);
        if (v < 0.9 * hi) continue;
        const double dx = x - centre.x, dy = y - centre.y;
        if (dx * dx + dy * dy > double(radius) * radius) continue;
        sx += v * x;
        sy += v * y;
        sw += v;
      }
    if (sw <= 0) throw std::runtime_error("chrome sphere image " + std::to_string(i) + ": the highlight is off the sphere");
    const double nx = (sx / sw - centre.x) / radius, ny = (centre.y - sy / sw) / radius;
    const double nz = std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny));
    // Mirror reflection of the view direction v = (0, 0, 1): L = 2 (n.v) n - v.
    const glm::dvec3 n(nx, ny, nz);
    const glm::dvec3 L = 2.0 * nz * n - glm::dvec3(0, 0, 1);
    dirs.push_back(glm::normalize(glm::vec3(L)));
  }
  return dirs;
}

std::shared_ptr<const PhotoSetValue> loadPhotoSet(const fs::path& path, const PhotoSetOptions& o) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path.string() + ": no such file or folder");
  std::vector<RawLight> lights;
  std::string colorSpace = o.colorSpace;
  fs::path maskPath;
  const bool isJson = fs::is_regular_file(path) && path.extension() == ".json";
  const fs::path dir = isJson ? path.parent_path() : path;
  if (isJson || fs::exists(dir / "lights.json")) {
    std::string fileSpace = colorSpace == "auto" ? std::string() : colorSpace;
    lights = readLightsJson(isJson ? path : dir / "lights.json", fileSpace, maskPath);
    if (colorSpace == "auto") colorSpace = fileSpace.empty() ? "auto" : fileSpace;
  } else if (fs::exists(dir / "filenames.txt") && fs::exists(dir / "light_directions.txt")) {
    lights = readDiligent(dir);
    if (fs::exists(dir / "mask.png")) maskPath = dir / "mask.png";
    if (colorSpace == "auto") colorSpace = "linear";  // DiLiGenT stores linear radiance
  } else {
    const auto images = sortedImages(dir, {"mask", "ambient", "dark"});
    if (images.empty()) throw std::runtime_error(dir.string() + ": no images, lights.json or DiLiGenT light files in this folder");
    if (static_cast<int>(images.size()) != o.turntable.count)
      throw std::runtime_error(dir.string() + ": " + std::to_string(images.size()) + " images but the turntable has " +
                               std::to_string(o.turntable.count) + " lights (parameter count)");
    const auto dirs = turntableDirections(o.turntable);
    for (std::size_t i = 0; i < images.size(); ++i) lights.push_back({images[i], dirs[i], glm::vec3(1.0f), false, {}});
    for (const char* m : {"mask.png", "mask.exr", "mask.tif"})
      if (fs::exists(dir / m)) maskPath = dir / m;
  }
  if (lights.size() < 3) throw std::runtime_error(path.string() + ": photometric stereo needs at least 3 lights, got " + std::to_string(lights.size()));

  // Photographs, decoded, ambient-subtracted, divided by their light's intensity.
  cv::Mat ambient;
  if (!o.ambient.empty()) ambient = readImageFile(o.ambient, colorSpaceOf(colorSpace));
  std::vector<cv::Mat> images;
  std::vector<PhotoLight> out;
  for (const RawLight& r : lights) {
    cv::Mat img = readImageFile(r.image, colorSpaceOf(colorSpace));
    if (!cv::checkRange(img)) throw std::runtime_error(r.image.string() + ": NaN or infinite pixels");
    if (!images.empty() && img.size() != images.front().size())
      throw std::runtime_error(r.image.string() + ": " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                               ", but " + out.front().source + " is " + std::to_string(images.front().cols) + "x" +
                               std::to_string(images.front().rows) + ": all photographs must have the same size");
    img = toRgb(img);
    if (!ambient.empty()) {
      cv::Mat amb = toRgb(ambient);
      if (amb.size() != img.size()) throw std::runtime_error(o.ambient.string() + ": the ambient frame's size differs from the photographs'");
      img = cv::max(img - amb, 0.0);
    }
    cv::multiply(img, cv::Scalar(1.0 / r.intensity.x, 1.0 / r.intensity.y, 1.0 / r.intensity.z), img);
    if (o.clipAtOne) img = cv::min(img, 1.0);
    images.push_back(o.rgb ? img : toGray601(img));
    PhotoLight l;
    l.direction = r.direction;
    l.intensity = r.intensity;
    l.isPoint = r.isPoint;
    l.position = r.position;
    l.source = r.image.string();
    out.push_back(l);
  }
  if (!o.chromeSphere.empty()) {
    auto sphereFiles = sortedImages(o.chromeSphere, {"mask"});
    if (sphereFiles.size() != out.size())
      throw std::runtime_error(o.chromeSphere.string() + ": " + std::to_string(sphereFiles.size()) + " chrome sphere images for " +
                               std::to_string(out.size()) + " photographs");
    std::vector<cv::Mat> sphere;
    for (const auto& f : sphereFiles) sphere.push_back(readImageFile(f, colorSpaceOf(colorSpace)));
    cv::Mat sphereMask;
    if (fs::exists(o.chromeSphere / "mask.png")) sphereMask = readMask(o.chromeSphere / "mask.png", sphere.front().size());
    const auto dirs = calibrateChromeSphere(sphere, sphereMask);
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i].direction = dirs[i];
      out[i].isPoint = false;
    }
  }
  std::vector<glm::vec3> dirs;
  std::vector<std::string> names;
  for (const auto& l : out) {
    dirs.push_back(l.isPoint ? glm::normalize(l.position) : l.direction);
    names.push_back(l.source);
  }
  checkLightSet(dirs, names);
  cv::Mat mask;
  if (!maskPath.empty()) mask = readMask(maskPath, images.front().size());
  return std::make_shared<PhotoSetValue>(std::move(images), std::move(out), std::move(mask));
}

}  // namespace skg
