#include "widgets/jobs/background_job.h"

#include <QApplication>
#include <QProgressDialog>
#include <QThread>
#include <QTimer>
#include <atomic>
#include <mutex>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace wildocc {

namespace {
// The worker writes, the GUI thread reads; no widget is touched here.
class SharedProgress final : public Progress {
 public:
  void begin(const std::string& label, size_t total) override {
    std::lock_guard lock(mutex_);
    label_ = label;
    total_ = total;
    done_ = 0;
  }
  void advance(size_t done) override { done_ = done; }
  void end() override { done_ = total_.load(); }
  bool cancelled() const override { return cancel_; }
  void request_cancel() { cancel_ = true; }
  void reset() {
    cancel_ = false;
    begin("", 0);
  }
  std::string label() const {
    std::lock_guard lock(mutex_);
    return label_;
  }
  size_t total() const { return total_; }
  size_t done() const { return done_; }

 private:
  mutable std::mutex mutex_;
  std::string label_;
  std::atomic<size_t> total_{0}, done_{0};
  std::atomic<bool> cancel_{false};
};
}  // namespace

struct BackgroundJob::Impl {
  QWidget* parent = nullptr;
  SharedProgress progress;
  QThread* thread = nullptr;
  QProgressDialog* dialog = nullptr;
  QTimer timer;
  bool ok = false, cancelled = false;
  bool polling = false;
  QString error;
};

BackgroundJob::BackgroundJob(QWidget* parent) : QObject(parent), impl_(std::make_unique<Impl>()) {
  impl_->parent = parent;
  impl_->timer.setInterval(100);
  connect(&impl_->timer, &QTimer::timeout, this, &BackgroundJob::poll);
}

BackgroundJob::~BackgroundJob() {
  if (impl_->thread) {
    impl_->progress.request_cancel();
    impl_->thread->wait();
    delete impl_->thread;
  }
}

bool BackgroundJob::running() const { return impl_->thread != nullptr; }

void BackgroundJob::cancel() { impl_->progress.request_cancel(); }

QString BackgroundJob::stage() const {
  const std::string label = impl_->progress.label();
  if (label.empty()) return {};
  return QString("%1 %2/%3").arg(QString::fromStdString(label)).arg(impl_->progress.done()).arg(impl_->progress.total());
}

bool BackgroundJob::start(const QString& title, Work work) {
  if (running()) return false;
  impl_->progress.reset();
  impl_->ok = impl_->cancelled = false;
  impl_->error.clear();
  impl_->thread = QThread::create([this, work = std::move(work)] {
    try {
      work(impl_->progress);
      impl_->ok = true;
    } catch (const Cancelled&) {
      impl_->cancelled = true;
    } catch (const std::exception& e) {
      impl_->error = QString::fromStdString(e.what());
    } catch (...) {
      impl_->error = tr("the job failed with an unknown error");
    }
  });
  if (impl_->parent) {
    impl_->dialog = new QProgressDialog(title, tr("Cancel"), 0, 0, impl_->parent);
    impl_->dialog->setWindowTitle(title);
    impl_->dialog->setWindowModality(Qt::WindowModal);
    impl_->dialog->setMinimumDuration(300);
    impl_->dialog->setAutoClose(false);
    impl_->dialog->setAutoReset(false);
    connect(impl_->dialog, &QProgressDialog::canceled, this, &BackgroundJob::cancel);
  }
  impl_->thread->start();
  impl_->timer.start();
  return true;
}

void BackgroundJob::poll() {
  // QProgressDialog::setValue runs the event loop when the dialog is modal,
  // and that loop fires this timer again: without the guard the inner call
  // finished the job and deleted the dialog under the outer one (a crash
  // seen in CI).
  if (!impl_->thread || impl_->polling) return;
  impl_->polling = true;
  if (impl_->dialog) {
    const size_t total = impl_->progress.total();
    impl_->dialog->setMaximum(static_cast<int>(std::min<size_t>(total, 1 << 30)));
    impl_->dialog->setValue(static_cast<int>(std::min(impl_->progress.done(), total)));
    impl_->dialog->setLabelText(impl_->progress.cancelled() ? tr("Cancelling…") : stage());
  }
  impl_->polling = false;
  if (!impl_->thread->isFinished()) return;
  impl_->timer.stop();
  impl_->thread->wait();
  delete impl_->thread;
  impl_->thread = nullptr;
  if (impl_->dialog) {
    // Hidden now, deleted later: a shown (window-modal) dialog would block
    // the window until the event loop next deletes it — after wait(), which
    // returns from inside a nested loop, that is not soon (a key lost in CI).
    impl_->dialog->hide();
    impl_->dialog->deleteLater();
    impl_->dialog = nullptr;
  }
  emit finished(impl_->ok, impl_->cancelled, impl_->error);
}

void BackgroundJob::wait() {
  while (running()) {
    QApplication::processEvents(QEventLoop::AllEvents, 50);
    QThread::msleep(10);
    poll();
  }
}

}  // namespace wildocc
