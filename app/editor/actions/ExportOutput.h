#pragma once
// "Export this output…": one output port written to a file the artist picks,
// with the format and encoding chosen in a dialog. The export is the graph's
// own sink node (SaveImage or SaveMesh) added to a snapshot, linked to the
// port, and cooked by OutputCook: the same writer, checks and messages as a
// sink in the graph, and the graph itself is not changed.

#include <filesystem>
#include <memory>
#include <string>

#include <QDialog>

#include "graph_runtime/Graph.h"

class QComboBox;
class QLineEdit;

namespace skg {

struct ExportChoice {
  std::filesystem::path path;      // absolute; the extension picks the format
  std::string bitDepth = "auto";   // SaveImage: auto, 8, 16, half, float
  std::string convention = "opengl";  // normal maps: opengl or directx
  std::string encoding = "auto";   // normal maps: auto, encoded, raw
};

// Which sink exports a value of this type ("" when none can).
std::string exporterFor(ValueType type);

// The snapshot with the export sink added and linked; its id in `sinkId`.
// Throws GraphError / std::runtime_error with the reason.
std::unique_ptr<Graph> graphWithExport(const Graph& graph, const std::string& node, const std::string& port, const ExportChoice& choice,
                                       std::string& sinkId);

// The dialog: file (with a browse button), bit depth, and for normal maps the
// Y convention and encoding.
class ExportOutputDialog : public QDialog {
  Q_OBJECT
public:
  ExportOutputDialog(const std::string& node, const std::string& port, ValueType type, const std::filesystem::path& folder,
                     QWidget* parent = nullptr);
  ExportChoice choice() const;

private:
  void updateOptions();
  ValueType type_;
  QLineEdit* path_ = nullptr;
  QComboBox* depth_ = nullptr;
  QComboBox* convention_ = nullptr;
  QComboBox* encoding_ = nullptr;
};

}  // namespace skg
