#pragma once
// Pipeline › Generate: the ground-truth pipeline for the current scan's
// window on a worker thread (progress dialog, Cancel), into the studio's cache
// for the sequence (reused while the config is unchanged) or a given folder.
// Unsaved edits are settled by the caller before it starts, and the result is
// not opened over edits made while it ran.
#include <QObject>
#include <QString>

namespace wildocc {

class BackgroundJob;
class StudioSession;

class PipelineController : public QObject {
  Q_OBJECT
 public:
  PipelineController(StudioSession& session, BackgroundJob& job, QObject* parent = nullptr);
  // Starts the job; false with `why` when it cannot (nothing open, a job
  // running, an unreadable config).
  bool start(const QString& out, QString* why);

 signals:
  void generated(const QString& folder);
  void failed(const QString& message, bool cancelled);

 private:
  StudioSession& session_;
  BackgroundJob& job_;
};

}  // namespace wildocc
