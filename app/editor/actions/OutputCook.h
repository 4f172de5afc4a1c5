#pragma once
// Writing a graph's outputs from the editor, off the UI thread: File -> Cook
// Outputs cooks every sink, "Export this output" cooks one port through a
// temporary sink (ExportOutput.h). A cook runs on a snapshot of the graph
// with the editor's memory cache, so what the views already computed is not
// computed again; progress and the summary come back on the UI thread. It
// never blocks editing: edits after the start apply to the next cook.

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <QObject>
#include <QString>

#include "app/editor/ThreadMailbox.h"
#include "graph_runtime/Evaluator.h"

namespace skg {

struct OutputCookSummary {
  std::vector<std::string> filesWritten;
  std::vector<std::string> failures;  // "node: message", for every requested node that did not end clean
  int nodesCooked = 0, nodesTotal = 0;
  bool cancelled = false;
  double seconds = 0;
  QString text() const;  // the summary an artist reads: files, failures, time
};

class OutputCook : public QObject {
  Q_OBJECT
public:
  explicit OutputCook(MemoryCache& cache, QObject* parent = nullptr);
  ~OutputCook() override;  // cancels a running cook and waits for it

  // Cooks `targets` of `snapshot` writing into `outputs`. Returns the reason
  // when it cannot start (one is running, no targets, output paths clash).
  std::string start(std::unique_ptr<Graph> snapshot, std::vector<std::string> targets, OutputPolicy outputs);
  bool running() const { return running_; }
  void cancel();
  const OutputCookSummary& lastSummary() const { return summary_; }

Q_SIGNALS:
  // `done` of the `total` nodes the cook visits have finished, the last being `node`.
  void progress(int done, int total, const QString& node);
  void finished();

private:
  MemoryCache& cache_;
  ThreadMailbox mailbox_{this};  // worker -> UI thread (progress, the summary)
  std::thread worker_;
  std::shared_ptr<CancelToken> cancel_;
  bool running_ = false;
  OutputCookSummary summary_;
};

}  // namespace skg
