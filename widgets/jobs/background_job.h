#pragma once
// Runs a core job (anything taking a Progress&) on a worker thread while the
// GUI stays live: a progress dialog shows the job's stage and count, and its
// Cancel button sets the flag the job polls (Progress::check_cancelled).
// The dialog polls the job's counters at 10 Hz, so the worker never touches
// a widget.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>

class QWidget;

namespace wildocc {

class Progress;

class BackgroundJob : public QObject {
  Q_OBJECT
 public:
  using Work = std::function<void(Progress&)>;
  // `parent` owns the progress dialog; nullptr runs without one (batch, tests).
  explicit BackgroundJob(QWidget* parent = nullptr);
  ~BackgroundJob() override;  // cancels and joins a running job

  // Refused (false) while a job runs.
  bool start(const QString& title, Work work);
  bool running() const;
  void cancel();
  // Blocks, processing events, until the job ends; for batch use and tests.
  void wait();
  QString stage() const;  // the job's current label and count, e.g. "aggregate 120/400"

 signals:
  // ok: finished; cancelled: stopped by Cancel; otherwise `error` says why.
  void finished(bool ok, bool cancelled, const QString& error);

 private:
  void poll();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wildocc
