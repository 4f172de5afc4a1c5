#pragma once
// The live 3D preview, rendered in a QOpenGLWidget by the same
// PreviewRenderer the headless node uses, with its GL entry points taken from
// Qt's context (the editor links Qt's GL, never OSMesa).
//
// What it shows. A LafortuneView node of the graph (the first one unless one
// is chosen): its inputs (mesh, frames, normal map, albedo) are cooked by the
// CookScheduler and uploaded when a new value arrives; its parameters (BRDF
// lobes, lights, camera, fine structure, specular mode) are read at every
// frame, so editing them redraws within a frame and recomputes nothing. And,
// while "follow selection" is on, any selected node with a NormalMap or Image
// output: that map on the graph's head (the LafortuneView's mesh, frames and
// albedo) or, when the graph has none, on the default head, without adding
// a node. A normal map goes on as the fine structure; an image as the albedo.
// Maps smaller than a face map can be tiled at the face map's texel scale.
//
// Viewer settings (not part of the graph, not undoable, as in any look-dev
// viewer): a lighting preset (the node's own lights; a studio or overcast
// environment; a flash at the camera; an equirectangular HDR/EXR file), the
// background, a turntable. Left drag orbits, right drag (or Shift + left)
// moves the light, the wheel dollies; on a LafortuneView each gesture is one
// undo step, on the default head it moves the viewer's own camera.

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <QOpenGLWidget>
#include <QTimer>

#include "graph_runtime/Parameter.h"
#include "graph_runtime/Value.h"
#include "preview/EnvironmentPresets.h"

namespace skg {

class CookScheduler;
class EditorModel;
class PreviewRenderer;
struct PreviewHead;
struct PrefilteredEnvironment;
struct PreviewSettings;

class PreviewWidget : public QOpenGLWidget {
  Q_OBJECT
public:
  enum class Background { Dark, Grey, Environment };

  PreviewWidget(EditorModel& model, CookScheduler& scheduler, QWidget* parent = nullptr);
  ~PreviewWidget() override;

  // The LafortuneView node shown: the first one in the graph unless one is chosen.
  void setViewNode(const std::string& id);
  const std::string& viewNode() const { return view_; }
  // The selection changed: show its map if it has one (and selection is followed).
  void showSelection(const std::string& node);
  void setFollowSelection(bool on);
  bool followsSelection() const { return followSelection_; }
  // The node whose map is on the head instead of the LafortuneView's inputs, or "".
  const std::string& mapNode() const { return mapNode_; }
  // True while the head on screen is the default head (no LafortuneView supplies one).
  bool showsDefaultHead() const { return headIsDefault_; }
  // Tile a map smaller than a 4096 x 2048 face map at that map's texel scale (true), or stretch it over the UVs.
  void setTileAtFaceScale(bool on);

  void setLighting(LightingPreset preset);
  LightingPreset lighting() const { return lighting_; }
  // Chooses the environment file and switches to LightingPreset::File; a bad
  // file shows its reason in the status line and leaves the lighting as it was.
  void setEnvironmentFile(const std::filesystem::path& file);
  // True once the current preset's environment is on the GPU (or the preset has none).
  bool lightingReady() const;
  // Why the last environment file was refused ("" when none was).
  const std::string& environmentError() const { return environmentError_; }
  void setBackground(Background b);
  Background background() const { return background_; }
  void setTurntable(bool on);
  bool turntable() const { return turntable_.isActive(); }

  // True when a head is to come: the LafortuneView's inputs are linked, or the default head is due.
  bool expectsHead() const { return graphHasHead() || view_.empty() || !mapNode_.empty(); }
  // True once the mesh and frames are uploaded (a head is on screen).
  bool hasHead() const { return hasHead_; }
  bool hasNormalMap() const { return hasNormals_; }
  // The normal map the renderer holds now (to tell when an edit's map is on screen).
  const Value* shownNormalMap() const { return normals_.get(); }
  const Value* shownAlbedo() const { return albedo_.get(); }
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
  ValuePtr inputValue(const std::string& port) const;
  ValuePtr mapValue() const;
  bool linked(const std::string& port) const;
  bool graphHasHead() const { return linked("mesh") && linked("frames"); }
  const ParamSet& viewParams() const;
  void setParams(std::initializer_list<std::pair<const char*, ParamValue>> values, int mergeKey);
  void requestDefaultHead();
  void requestEnvironment();
  void syncHead();
  void syncMaps();
  void applyViewerSettings(PreviewSettings& s);

  EditorModel& model_;
  CookScheduler& scheduler_;
  std::string view_, mapNode_;
  bool viewChosen_ = false, followSelection_ = true, tileAtFaceScale_ = true;
  std::unique_ptr<PreviewRenderer> renderer_;
  ValuePtr mesh_, frames_, normals_, albedo_;  // what the renderer holds now
  bool hasHead_ = false, hasNormals_ = false, headAnnounced_ = false;
  // The default head: requested once, uploaded when it arrives.
  std::shared_ptr<const PreviewHead> defaultHead_;
  bool defaultHeadRequested_ = false, headIsDefault_ = false, defaultAlbedoShown_ = false;
  ParamSet viewerParams_;  // a LafortuneView's defaults, for the default head's camera and BRDF
  // Lighting.
  LightingPreset lighting_ = LightingPreset::Graph;
  std::map<LightingPreset, std::shared_ptr<const PrefilteredEnvironment>> environments_;  // prepared
  LightingPreset uploadedEnvironment_ = LightingPreset::Graph;  // which one the renderer holds
  bool environmentPending_ = false;
  std::string environmentError_;
  Background background_ = Background::Dark;
  QTimer turntable_;
  std::chrono::steady_clock::time_point turntableLast_;
  double turntableDeg_ = 0.0;
  double frameMs_ = 0;
  int frameCount_ = 0;
  QPoint lastMouse_;
  Qt::MouseButton dragButton_ = Qt::NoButton;
  std::string glError_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);  // lets pool tasks see the widget is gone
};

}  // namespace skg
