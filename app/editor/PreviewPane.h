#pragma once
// The 3D preview's dock: the PreviewWidget with its two rows of controls and
// its status line. The first row edits the shown LafortuneView (fine
// structure, specular mode: graph parameters, undoable); the second holds the
// viewer's own settings (follow selection, tiling, lighting preset,
// environment file, background, turntable), which are not part of the graph.

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;

namespace skg {

class EditorModel;
class PreviewWidget;

class PreviewPane : public QWidget {
  Q_OBJECT
public:
  PreviewPane(EditorModel& model, PreviewWidget* preview, QWidget* parent = nullptr);

private:
  void syncToggles();
  void chooseEnvironmentFile();

  EditorModel& model_;
  PreviewWidget* preview_;
  QCheckBox* fineStructure_ = nullptr;
  QComboBox* specular_ = nullptr;
  QComboBox* lighting_ = nullptr;
  QComboBox* background_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace skg
