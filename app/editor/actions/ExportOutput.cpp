#include "ExportOutput.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>

#include "graph_runtime/AtomicFile.h"
#include "graph_runtime/Errors.h"

namespace skg {

std::string exporterFor(ValueType type) {
  switch (type) {
    case ValueType::Image:
    case ValueType::NormalMap:
    case ValueType::LabelMap: return "SaveImage";
    case ValueType::Mesh: return "SaveMesh";
    default: return "";
  }
}

std::unique_ptr<Graph> graphWithExport(const Graph& graph, const std::string& node, const std::string& port, const ExportChoice& c,
                                       std::string& sinkId) {
  const auto it = graph.nodes().find(node);
  if (it == graph.nodes().end()) throw GraphError("no node '" + node + "'");
  const OutputPortSpec* out = it->second.type->findOutput(port);
  if (!out) throw GraphError("node '" + node + "' has no output '" + port + "'");
  const std::string exporter = exporterFor(out->type);
  if (exporter.empty()) throw GraphError("output '" + node + "." + port + "' holds no image or mesh to export");
  auto g = std::make_unique<Graph>(graph);
  sinkId = g->addNode(exporter, "export_" + node + "_" + port);
  g->setParamText(sinkId, "path", c.path.string());
  if (exporter == "SaveImage") {
    g->setParamText(sinkId, "bit_depth", c.bitDepth);
    g->setParamText(sinkId, "normal_convention", c.convention);
    g->setParamText(sinkId, "normal_encoding", c.encoding);
    g->connect(node + "." + port, sinkId + ".image");
  } else {
    g->connect(node + "." + port, sinkId + ".mesh");
  }
  return g;
}

ExportOutputDialog::ExportOutputDialog(const std::string& node, const std::string& port, ValueType type, const std::filesystem::path& folder,
                                       QWidget* parent)
    : QDialog(parent), type_(type) {
  setWindowTitle(QString::fromStdString("Export " + node + "." + port));
  auto* form = new QFormLayout(this);
  auto* row = new QHBoxLayout;
  const bool mesh = type == ValueType::Mesh;
  path_ = new QLineEdit(QString::fromStdString((folder / (node + "_" + port + (mesh ? ".glb" : type == ValueType::NormalMap ? ".exr" : ".png"))).string()));
  auto* browse = new QPushButton("Browse…");
  row->addWidget(path_);
  row->addWidget(browse);
  form->addRow("File", row);
  const QString filter = mesh ? "glTF binary (*.glb);;glTF (*.gltf);;Wavefront OBJ (*.obj)" : "PNG (*.png);;OpenEXR (*.exr);;TIFF (*.tif *.tiff)";
  connect(browse, &QPushButton::clicked, this, [this, filter] {
    const QString f = QFileDialog::getSaveFileName(this, windowTitle(), path_->text(), filter);
    if (!f.isEmpty()) path_->setText(f);
  });
  if (!mesh) {
    depth_ = new QComboBox;
    form->addRow("Bits per channel", depth_);
    connect(path_, &QLineEdit::textChanged, this, &ExportOutputDialog::updateOptions);
  }
  if (type == ValueType::NormalMap) {
    convention_ = new QComboBox;
    convention_->addItem("OpenGL (+Y up: Blender, Maya, Unity, glTF)", "opengl");
    convention_->addItem("DirectX (-Y: Unreal, 3ds Max, Substance DirectX)", "directx");
    form->addRow("Y convention", convention_);
    encoding_ = new QComboBox;
    form->addRow("Encoding", encoding_);
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
  updateOptions();
}

void ExportOutputDialog::updateOptions() {
  if (!depth_) return;
  const std::string ext = lowerExtension(path_->text().toStdString());
  const bool floatFile = ext == ".exr";
  const QString keep = depth_->currentData().toString();
  depth_->clear();
  if (floatFile) {
    depth_->addItem("float (32-bit)", "float");
    depth_->addItem("half (16-bit float)", "half");
  } else {
    depth_->addItem("16-bit", "16");
    depth_->addItem("8-bit", "8");
  }
  if (const int i = depth_->findData(keep); i >= 0) depth_->setCurrentIndex(i);
  if (encoding_) {
    const QString keepEnc = encoding_->currentData().toString();
    encoding_->clear();
    encoding_->addItem("encoded ((n + 1) / 2)", "encoded");
    if (floatFile) encoding_->addItem("raw (xyz floats)", "raw");
    if (const int i = encoding_->findData(keepEnc); i >= 0) encoding_->setCurrentIndex(i);
  }
}

ExportChoice ExportOutputDialog::choice() const {
  ExportChoice c;
  c.path = path_->text().toStdString();
  if (depth_) c.bitDepth = depth_->currentData().toString().toStdString();
  if (convention_) c.convention = convention_->currentData().toString().toStdString();
  if (encoding_) c.encoding = encoding_->currentData().toString().toStdString();
  return c;
}

}  // namespace skg
