#include "PreviewPane.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "EditorModel.h"
#include "PreviewWidget.h"

namespace skg {

PreviewPane::PreviewPane(EditorModel& model, PreviewWidget* preview, QWidget* parent)
    : QWidget(parent), model_(model), preview_(preview) {
  auto* pl = new QVBoxLayout(this);
  pl->setContentsMargins(0, 0, 0, 0);
  pl->setSpacing(2);
  // Row 1: the LafortuneView's own switches.
  auto* bar = new QHBoxLayout;
  fineStructure_ = new QCheckBox("Fine structure");
  fineStructure_->setObjectName("fineStructure");
  fineStructure_->setChecked(true);
  specular_ = new QComboBox;
  specular_->setObjectName("specularMode");
  specular_->addItems({"pixel", "vertex"});
  specular_->setToolTip("Lafortune lobes on the per-pixel normal, or on vertex normals (the paper's 2001 hardware)");
  auto* follow = new QCheckBox("Follow selection");
  follow->setObjectName("followSelection");
  follow->setChecked(preview_->followsSelection());
  follow->setToolTip("Show the selected node's normal map or image on the head");
  auto* tile = new QCheckBox("Tile");
  tile->setObjectName("tileAtFaceScale");
  tile->setChecked(true);
  tile->setToolTip("Repeat a map smaller than a 4096 x 2048 face map at the face map's texel size (off: stretch it over the UVs)");
  bar->addWidget(fineStructure_);
  bar->addWidget(new QLabel("Specular:"));
  bar->addWidget(specular_);
  bar->addWidget(follow);
  bar->addWidget(tile);
  bar->addStretch();
  // Row 2: the viewer's lighting and presentation.
  auto* bar2 = new QHBoxLayout;
  lighting_ = new QComboBox;
  lighting_->setObjectName("lightingPreset");
  lighting_->addItems({"graph lights", "studio", "overcast", "flash"});
  lighting_->setToolTip("graph lights: the LafortuneView's own; studio, overcast: image-based lighting; flash: one light at the camera");
  auto* file = new QPushButton("HDR…");
  file->setObjectName("environmentFile");
  file->setToolTip("Light the head with an equirectangular HDR or EXR environment");
  auto* background = background_ = new QComboBox;
  background->setObjectName("previewBackground");
  background->addItems({"dark", "grey", "environment"});
  background->setToolTip("Background; 'environment' shows the lighting environment behind the head (softened)");
  auto* turntable = new QCheckBox("Turntable");
  turntable->setObjectName("turntable");
  bar2->addWidget(new QLabel("Light:"));
  bar2->addWidget(lighting_);
  bar2->addWidget(file);
  bar2->addWidget(new QLabel("Back:"));
  bar2->addWidget(background);
  bar2->addWidget(turntable);
  bar2->addStretch();
  status_ = new QLabel;
  // A long status (a failure's reason) must not widen the dock and so resize the view: it is cut, whole in the tooltip.
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  status_->setObjectName("previewStatus");
  pl->addLayout(bar);
  pl->addLayout(bar2);
  pl->addWidget(preview_, 1);
  pl->addWidget(status_);

  connect(&model_, &EditorModel::paramChanged, this, &PreviewPane::syncToggles);
  connect(&model_, &EditorModel::graphReset, this, &PreviewPane::syncToggles);
  connect(fineStructure_, &QCheckBox::toggled, this, [this](bool on) {
    if (!preview_->viewNode().empty()) model_.setParam(preview_->viewNode(), "fine_structure", ParamValue(on));
  });
  connect(specular_, &QComboBox::currentTextChanged, this, [this](const QString& t) {
    if (!preview_->viewNode().empty()) model_.setParam(preview_->viewNode(), "specular", ParamValue(t.toStdString()));
  });
  connect(follow, &QCheckBox::toggled, preview_, &PreviewWidget::setFollowSelection);
  connect(tile, &QCheckBox::toggled, preview_, &PreviewWidget::setTileAtFaceScale);
  connect(lighting_, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (i >= 0 && i <= int(LightingPreset::Flash)) preview_->setLighting(LightingPreset(i));
    else preview_->setLighting(LightingPreset::File);
  });
  connect(file, &QPushButton::clicked, this, &PreviewPane::chooseEnvironmentFile);
  connect(background, &QComboBox::currentIndexChanged, this,
          [this](int i) { preview_->setBackground(PreviewWidget::Background(std::clamp(i, 0, 2))); });
  connect(turntable, &QCheckBox::toggled, preview_, &PreviewWidget::setTurntable);
  connect(preview_, &PreviewWidget::frameDrawn, this, [this] {
    const QString text = preview_->statusText();
    status_->setText(text);
    status_->setToolTip(text);
    // The viewer's settings may change from outside (the command line, a loaded file):
    // a file's environment, once loaded, is one more preset in the list.
    if (preview_->lighting() == LightingPreset::File && lighting_->count() == int(LightingPreset::File)) lighting_->addItem("HDR file");
    QSignalBlocker a(lighting_), b(background_);
    lighting_->setCurrentIndex(int(preview_->lighting()));
    background_->setCurrentIndex(int(preview_->background()));
  });
}

void PreviewPane::syncToggles() {
  const std::string v = preview_->viewNode();
  if (!model_.graph().hasNode(v)) return;
  const ParamSet& p = model_.graph().node(v).params;
  QSignalBlocker a(fineStructure_), b(specular_);
  fineStructure_->setChecked(p.getBool("fine_structure"));
  specular_->setCurrentText(QString::fromStdString(p.getString("specular")));
}

void PreviewPane::chooseEnvironmentFile() {
  const QString start = model_.path().empty() ? QString() : QString::fromStdString(model_.path().parent_path().string());
  const QString file = QFileDialog::getOpenFileName(this, "Environment", start, "HDR environments (*.exr *.hdr *.tif *.tiff *.png);;All files (*)");
  if (!file.isEmpty()) preview_->setEnvironmentFile(file.toStdString());
}

}  // namespace skg
