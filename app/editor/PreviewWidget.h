#pragma once
// The live 3D preview: a LafortuneView node rendered in a QOpenGLWidget by
// the same PreviewRenderer the headless node uses, with its GL entry points
// taken from Qt's context (the editor links Qt's GL, never OSMesa).
//
// Its inputs (mesh, frames, normal map, albedo) are cooked by the
// CookScheduler; they are uploaded when a new value arrives. The node's
// own parameters (BRDF lobes, lights, camera, fine structure, specular mode)
// are read from the graph at every frame: editing them redraws within a frame
// and recomputes nothing upstream. Left drag orbits, right drag (or Shift +
// left) moves the light, the wheel dollies; each gesture is one undo step.

#include <chrono>
#include <memory>
#include <string>

#include <QOpenGLWidget>

#include "graph_runtime/Parameter.h"
#include "graph_runtime/Value.h"

class QCheckBox;
class QComboBox;
class QLabel;

namespace skg {

class CookScheduler;
class EditorModel;
class PreviewRenderer;

class PreviewWidget : public QOpenGLWidget {
  Q_OBJECT
public:
  PreviewWidget(EditorModel& model, CookScheduler& scheduler, QWidget* parent = nullptr);
  ~PreviewWidget() override;

  // The LafortuneView node shown: the first one in the graph unless one is chosen.
  void setViewNode(const std::string& id);
  const std::string& viewNode() const { return view_; }
  // True once the mesh and frames are uploaded (a head is on screen).
  bool hasHead() const { return hasHead_; }
  bool hasNormalMap() const { return hasNormals_; }
  // The normal map the renderer holds now (to tell when an edit's map is on screen).
  const Value* shownNormalMap() const { return normals_.get(); }
  double lastFrameMs() const { return frameMs_; }
  int framesDrawn() const { return frameCount_; }
  int uploads() const;
  QString statusText() const;

Q_SIGNALS:
  void frameDrawn();
  void headShown();  // the first frame with the head on it

protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

private:
  void chooseViewNode();
  void updateWanted();
  void onResult(const std::string& node);
  ValuePtr inputValue(const std::string& port) const;
  bool linked(const std::string& port) const;
  void setParams(std::initializer_list<std::pair<const char*, ParamValue>> values, int mergeKey);

  EditorModel& model_;
  CookScheduler& scheduler_;
  std::string view_;
  bool viewChosen_ = false;
  std::unique_ptr<PreviewRenderer> renderer_;
  ValuePtr mesh_, frames_, normals_, albedo_;  // what the renderer holds now
  bool hasHead_ = false, hasNormals_ = false, headAnnounced_ = false;
  double frameMs_ = 0;
  int frameCount_ = 0;
  QPoint lastMouse_;
  Qt::MouseButton dragButton_ = Qt::NoButton;
  std::string glError_;
};

}  // namespace skg
