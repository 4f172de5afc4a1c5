#include "ValueDisplay.h"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QStringList>
#include <opencv2/imgproc.hpp>

#include "graph_runtime/values/ImageValue.h"
#include "graph_runtime/values/LabelMapValue.h"
#include "graph_runtime/values/MeshValue.h"
#include "graph_runtime/values/NormalMapValue.h"
#include "graph_runtime/values/PhotoSetValue.h"
#include "graph_runtime/values/ReportValue.h"
#include "graph_runtime/values/TangentFramesValue.h"
#include "io/ImageFile.h"

namespace skg {

namespace {

cv::Mat shrink(const cv::Mat& m, int maxSide, int interpolation = cv::INTER_AREA) {
  if (maxSide <= 0 || std::max(m.cols, m.rows) <= maxSide) return m;
  const double s = double(maxSide) / std::max(m.cols, m.rows);
  cv::Mat out;
  cv::resize(m, out, cv::Size(std::max(1, int(m.cols * s)), std::max(1, int(m.rows * s))), 0, 0, interpolation);
  return out;
}

// float32 display values in [0,1] (1 or 3 channels, RGB order) -> QImage.
QImage toQImage(const cv::Mat& f) {
  cv::Mat rgb;
  if (f.channels() == 1) cv::cvtColor(f, rgb, cv::COLOR_GRAY2RGB);
  else rgb = f;
  cv::Mat bytes;
  rgb.convertTo(bytes, CV_8UC3, 255.0);
  QImage img(bytes.cols, bytes.rows, QImage::Format_RGB888);
  for (int y = 0; y < bytes.rows; ++y) std::memcpy(img.scanLine(y), bytes.ptr(y), std::size_t(bytes.cols) * 3);
  return img;
}

cv::Mat pickChannel(const cv::Mat& image, DisplayChannel c) {
  const int n = image.channels();
  if (c == DisplayChannel::RGB) {
    if (n == 1) return image;
    cv::Mat rgb;
    if (n == 2) {
      cv::Mat planes[2];
      cv::split(image, planes);
      cv::merge(std::vector<cv::Mat>{planes[0], planes[1], cv::Mat::zeros(image.size(), CV_32F)}, rgb);
    } else if (n == 4) {
      cv::cvtColor(image, rgb, cv::COLOR_RGBA2RGB);
    } else {
      rgb = image;
    }
    return rgb;
  }
  const int index = c == DisplayChannel::R ? 0 : c == DisplayChannel::G ? 1 : c == DisplayChannel::B ? 2 : 3;
  if (index >= n) return cv::Mat(image.size(), CV_32F, cv::Scalar(c == DisplayChannel::A ? 1.0 : 0.0));
  cv::Mat out;
  cv::extractChannel(image, out, index);
  return out;
}

QImage imagePicture(const cv::Mat& image, const DisplayOptions& o) {
  cv::Mat m = pickChannel(shrink(image, o.maxSide), o.channel).clone();
  // Colour is linear in memory; a screen wants sRGB. Alpha and single
  // channels are data, shown as they are.
  if (o.channel == DisplayChannel::RGB && m.channels() == 3) {
    cv::max(m, 0.0, m);
    linearToSrgbInPlace(m);
  }
  cv::min(cv::max(m, 0.0), 1.0, m);
  return toQImage(m);
}

QImage normalPicture(const NormalMapValue& v, const DisplayOptions& o) {
  const cv::Mat n = shrink(v.normals(), o.maxSide);
  cv::Mat out(n.size(), CV_32FC3);
  const glm::vec3 light = glm::normalize(glm::vec3(-0.5f, 0.6f, 0.62f));  // from the upper left, as relief maps are lit
  for (int y = 0; y < n.rows; ++y) {
    const auto* src = n.ptr<cv::Vec3f>(y);
    auto* dst = out.ptr<cv::Vec3f>(y);
    for (int x = 0; x < n.cols; ++x) {
      const cv::Vec3f& v3 = src[x];
      if (o.normals == NormalDisplay::Relief) {
        // Rows run downward in memory while +y of the normal points up the texture.
        const float s = std::clamp(v3[0] * light.x + v3[1] * light.y + v3[2] * light.z, 0.0f, 1.0f);
        dst[x] = cv::Vec3f(s, s, s);
      } else {
        dst[x] = cv::Vec3f(v3[0] * 0.5f + 0.5f, v3[1] * 0.5f + 0.5f, v3[2] * 0.5f + 0.5f);
      }
    }
  }
  if (o.channel != DisplayChannel::RGB && o.normals == NormalDisplay::Encoded) out = pickChannel(out, o.channel);
  return toQImage(out);
}

// The mesh's UV layout: every triangle's edges in [0, 1]^2 (v up, as a
// texture is seen), what shows where the maps land and how islands sit.
QImage uvLayoutPicture(const MeshData& mesh, int side) {
  QImage img(side, side, QImage::Format_RGB32);
  img.fill(QColor(30, 30, 32));
  if (mesh.uvs.size() != mesh.positions.size() || mesh.uvs.empty()) return img;
  QPainter p(&img);
  p.setPen(QPen(QColor(120, 120, 128), 0));
  p.drawRect(0, 0, side - 1, side - 1);
  p.setPen(QPen(QColor(110, 200, 255), 0));  // cosmetic: one pixel at any size
  auto at = [&](unsigned i) {
    const glm::vec2 uv = mesh.uvs[i];
    return QPointF(double(uv.x) * side, (1.0 - double(uv.y)) * side);
  };
  std::vector<QLineF> lines;
  lines.reserve(mesh.triangles.size() * 3);
  for (const glm::uvec3& t : mesh.triangles) {
    if (t.x >= mesh.uvs.size() || t.y >= mesh.uvs.size() || t.z >= mesh.uvs.size()) continue;
    lines.emplace_back(at(t.x), at(t.y));
    lines.emplace_back(at(t.y), at(t.z));
    lines.emplace_back(at(t.z), at(t.x));
  }
  p.drawLines(lines.data(), int(lines.size()));
  return img;
}

QImage labelPicture(const LabelMapValue& v, const DisplayOptions& o) {
  const cv::Mat l = shrink(v.labels(), o.maxSide, cv::INTER_NEAREST);
  QImage img(l.cols, l.rows, QImage::Format_RGB32);
  for (int y = 0; y < l.rows; ++y) {
    auto* dst = reinterpret_cast<QRgb*>(img.scanLine(y));
    const int* src = l.ptr<int>(y);
    for (int x = 0; x < l.cols; ++x) dst[x] = regionColor(src[x]);
  }
  return img;
}

}  // namespace

QImage framesPicture(const MeshData& mesh, const TangentFramesData& f, int side) {
  const std::size_t n = mesh.positions.size();
  if (f.dU.size() != n || f.dV.size() != n || f.normal.size() != n || mesh.uvs.size() != n) return {};
  QImage img = uvLayoutPicture(mesh, side);
  {  // the layout dimmed under the glyphs
    QPainter dim(&img);
    dim.fillRect(img.rect(), QColor(30, 30, 32, 170));
  }
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  // One glyph per cell of a 32 x 32 grid over the UVs (the vertex nearest the
  // cell's centre), so the field reads evenly whatever the mesh's density.
  constexpr int kCells = 32;
  std::vector<std::size_t> pick(kCells * kCells, n);
  std::vector<float> best(kCells * kCells, 1e9f);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec2 uv = mesh.uvs[i] * float(kCells);
    if (!(uv.x >= 0 && uv.y >= 0 && uv.x < kCells && uv.y < kCells)) continue;
    const int cx = int(uv.x), cy = int(uv.y);
    const float d = glm::length(uv - glm::vec2(float(cx) + 0.5f, float(cy) + 0.5f));
    if (d < best[std::size_t(cy * kCells + cx)]) best[std::size_t(cy * kCells + cx)] = d, pick[std::size_t(cy * kCells + cx)] = i;
  }
  const double length = 0.4 * side / kCells;
  std::vector<QLineF> red, green, magenta;
  for (const std::size_t i : pick) {
    if (i == n) continue;
    const glm::vec3 du = f.dU[i], dv = f.dV[i], nn = f.normal[i];
    const float lu = glm::length(du), lv = glm::length(dv);
    if (lu < 1e-12f || lv < 1e-12f) continue;
    // dV in dU's frame of the tangent plane: angle from dU, signed by the frame's handedness.
    const float cosine = std::clamp(glm::dot(du, dv) / (lu * lv), -1.0f, 1.0f);
    const bool mirrored = glm::dot(nn, glm::cross(du, dv)) < 0.0f;
    const double angle = std::acos(double(cosine));
    const double ratio = std::clamp(double(lv / lu), 0.25, 2.0);
    const QPointF at(double(mesh.uvs[i].x) * side, (1.0 - double(mesh.uvs[i].y)) * side);
    red.emplace_back(at, at + QPointF(length, 0));
    // Picture y runs down: +v (and a right-handed dV) points up.
    const QPointF tip = at + QPointF(std::cos(angle), -std::sin(angle)) * (length * ratio);
    (mirrored ? magenta : green).emplace_back(at, tip);
  }
  p.setPen(QPen(QColor(235, 70, 60), 1.2));
  p.drawLines(red.data(), int(red.size()));
  p.setPen(QPen(QColor(80, 220, 90), 1.2));
  p.drawLines(green.data(), int(green.size()));
  p.setPen(QPen(QColor(230, 80, 230), 1.2));
  p.drawLines(magenta.data(), int(magenta.size()));
  return img;
}

int thumbnailOutput(const NodeTypeInfo& type) {
  if (type.sink || type.category == "Render") return -1;
  for (std::size_t i = 0; i < type.outputs.size(); ++i) {
    const ValueType t = type.outputs[i].type;
    if (t == ValueType::Image || t == ValueType::NormalMap || t == ValueType::LabelMap || t == ValueType::PhotoSet) return int(i);
  }
  return -1;
}

QRgb regionColor(int label) {
  static const QRgb palette[] = {qRgb(230, 159, 0), qRgb(86, 180, 233), qRgb(0, 158, 115), qRgb(240, 228, 66),
                                 qRgb(0, 114, 178), qRgb(213, 94, 0),   qRgb(204, 121, 167), qRgb(160, 160, 160)};
  if (label < 0) return qRgb(40, 40, 40);
  return palette[label % 8];
}

namespace {

// The value's pixel under `at`, or (-1, -1).
QPoint pixelUnder(const cv::Mat& m, QPointF at) {
  if (m.empty() || at.x() < 0 || at.y() < 0 || at.x() >= 1 || at.y() >= 1) return {-1, -1};
  return {std::min(m.cols - 1, int(at.x() * m.cols)), std::min(m.rows - 1, int(at.y() * m.rows))};
}

QString floats(const cv::Mat& m, QPoint p) {
  QStringList parts;
  const float* px = m.ptr<float>(p.y()) + std::size_t(p.x()) * std::size_t(m.channels());
  for (int c = 0; c < m.channels(); ++c) parts << QString::number(double(px[c]), 'f', 5);
  return parts.join(" ");
}

}  // namespace

QString describePixel(const Value& value, QPointF at) {
  switch (value.type()) {
    case ValueType::NormalMap: {
      const cv::Mat& n = static_cast<const NormalMapValue&>(value).normals();
      const QPoint p = pixelUnder(n, at);
      if (p.x() < 0) return {};
      const cv::Vec3f v = n.at<cv::Vec3f>(p.y(), p.x());
      const double tilt = std::acos(std::clamp(double(v[2]), -1.0, 1.0)) * 180.0 / CV_PI;
      const double azimuth = std::atan2(double(v[1]), double(v[0])) * 180.0 / CV_PI;
      return QString("(%1, %2)  n (%3, %4, %5)  tilt %6°  azimuth %7°")
          .arg(p.x())
          .arg(p.y())
          .arg(double(v[0]), 0, 'f', 5)
          .arg(double(v[1]), 0, 'f', 5)
          .arg(double(v[2]), 0, 'f', 5)
          .arg(tilt, 0, 'f', 2)
          .arg(azimuth, 0, 'f', 1);
    }
    case ValueType::Image:
    case ValueType::PhotoSet: {
      const cv::Mat* m = nullptr;
      if (value.type() == ValueType::Image) {
        m = &static_cast<const ImageValue&>(value).image();
      } else if (const auto& photos = static_cast<const PhotoSetValue&>(value).images(); !photos.empty()) {
        m = &photos.front();
      }
      if (!m || m->depth() != CV_32F) return {};
      const QPoint p = pixelUnder(*m, at);
      if (p.x() < 0) return {};
      return QString("(%1, %2)  %3 %4").arg(p.x()).arg(p.y()).arg(m->channels() == 1 ? "value" : "linear").arg(floats(*m, p));
    }
    case ValueType::LabelMap: {
      const cv::Mat& l = static_cast<const LabelMapValue&>(value).labels();
      const QPoint p = pixelUnder(l, at);
      if (p.x() < 0) return {};
      return QString("(%1, %2)  label %3").arg(p.x()).arg(p.y()).arg(l.at<int>(p.y(), p.x()));
    }
    default:
      return {};
  }
}

QImage displayImage(const Value& value, const DisplayOptions& o) {
  switch (value.type()) {
    case ValueType::Image:
      return imagePicture(static_cast<const ImageValue&>(value).image(), o);
    case ValueType::NormalMap:
      return normalPicture(static_cast<const NormalMapValue&>(value), o);
    case ValueType::LabelMap:
      return labelPicture(static_cast<const LabelMapValue&>(value), o);
    case ValueType::PhotoSet: {
      const auto& images = static_cast<const PhotoSetValue&>(value).images();
      return images.empty() ? QImage() : imagePicture(images.front(), o);
    }
    case ValueType::Mesh:
      return uvLayoutPicture(static_cast<const MeshValue&>(value).mesh(), o.maxSide > 0 ? o.maxSide : 1024);
    default:
      return {};
  }
}

QString describeValue(const Value& value) {
  auto size = [](const cv::Mat& m) { return QString("%1 x %2").arg(m.cols).arg(m.rows); };
  switch (value.type()) {
    case ValueType::Image: {
      const auto& m = static_cast<const ImageValue&>(value).image();
      return QString("Image %1, %2 channel(s)").arg(size(m)).arg(m.channels());
    }
    case ValueType::NormalMap:
      return "NormalMap " + size(static_cast<const NormalMapValue&>(value).normals());
    case ValueType::LabelMap: {
      const auto& v = static_cast<const LabelMapValue&>(value);
      return QString("LabelMap %1, %2 regions").arg(size(v.labels())).arg(v.names().size());
    }
    case ValueType::PhotoSet: {
      const auto& v = static_cast<const PhotoSetValue&>(value);
      return QString("PhotoSet: %1 photographs").arg(v.images().size()) +
             (v.images().empty() ? QString() : ", " + size(v.images().front()));
    }
    case ValueType::Mesh: {
      const auto& m = static_cast<const MeshValue&>(value).mesh();
      return QString("Mesh: %1 vertices, %2 triangles").arg(m.positions.size()).arg(m.triangles.size());
    }
    case ValueType::TangentFrames:
      return "TangentFrames";
    case ValueType::Report:
      return "Report: " + QString::fromStdString(static_cast<const ReportValue&>(value).doc().dump()).left(200);
  }
  return {};
}

}  // namespace skg
