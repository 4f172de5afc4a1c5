#include "EditorStyle.h"

#include <map>

namespace skg {

QColor categoryColor(const std::string& category) {
  static const std::map<std::string, QColor> colors{
      {"Input", QColor(70, 110, 160)},  {"Output", QColor(150, 70, 70)},    {"Capture", QColor(60, 130, 110)},
      {"Synthesis", QColor(140, 100, 40)}, {"Mesh", QColor(100, 80, 150)}, {"Render", QColor(160, 60, 120)},
      {"Assembly", QColor(90, 130, 50)},   {"Instance", QColor(40, 115, 135)},
  };
  auto it = colors.find(category);
  return it == colors.end() ? QColor(90, 90, 90) : it->second;
}

QColor valueTypeColor(ValueType type) {
  switch (type) {
    case ValueType::Image: return QColor(230, 200, 90);
    case ValueType::NormalMap: return QColor(130, 130, 255);
    case ValueType::PhotoSet: return QColor(90, 210, 200);
    case ValueType::LabelMap: return QColor(240, 140, 60);
    case ValueType::Mesh: return QColor(200, 120, 220);
    case ValueType::TangentFrames: return QColor(240, 100, 140);
    case ValueType::Report: return QColor(180, 180, 180);
  }
  return Qt::gray;
}

QColor nodeStateColor(NodeState state) {
  switch (state) {
    case NodeState::Dirty: return QColor(120, 120, 120);
    case NodeState::Computing: return QColor(240, 190, 40);
    case NodeState::Clean: return QColor(80, 200, 100);
    case NodeState::Error: return QColor(230, 60, 60);
  }
  return Qt::gray;
}

}  // namespace skg
