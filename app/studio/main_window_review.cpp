// The review campaign in the window (issue 39; docs/label-editing.md, "A
// review campaign"): accept / reject the shown scan, step to the next scan
// nobody reviewed, and a spot-check sample the scan list and the steps keep
// to. The verdicts live in the review panel's review.json.
#include <QDateTime>
#include <QEvent>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QStyle>

#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "app/studio/panels/review_panel.h"
#include "app/studio/panels/sequence_panel.h"
#include "app/studio/session/studio_session.h"
#include "core/editing/review_campaign.h"
#include "core/rellis/layout.h"

namespace wildocc {

void MainWindow::set_review_user(const QString& user) {
  review_user_ = user.toStdString();
  editor_->set_user(review_user_);
}

namespace {
uint32_t frame_of_scan(const Sequence& seq, int scan) { return seq.frame(static_cast<size_t>(scan)); }
}  // namespace

bool MainWindow::can_review() {
  if (sequence() && session_->labels_dir() && current_scan() >= 0) return true;
  status_->setText(tr("a review needs a labels folder: File › Open labels folder…"));
  return false;
}

bool MainWindow::accept_scan() {
  if (!can_review()) return false;
  // Its unsaved edits are saved first, by the one rule every save follows.
  const auto dirty = editor_->dirty_scans();
  if (std::find(dirty.begin(), dirty.end(), static_cast<size_t>(current_scan())) != dirty.end()) {
    QString error;
    if (!save_labels(&error)) {
      status_->setText(tr("scan not accepted: its edits could not be saved: %1").arg(error));
      return false;
    }
  }
  return give_verdict(verdict_now(ScanStatus::Accepted, review_user_));
}

bool MainWindow::reject_scan(std::optional<QString> comment) {
  if (!can_review()) return false;
  if (!comment) {
    bool ok = false;
    const QString scan = QString::fromStdString(layout::frame_name(frame_of_scan(*sequence(), current_scan())));
    const QString text = QInputDialog::getText(this, tr("Reject scan"), tr("Why is scan %1 rejected?").arg(scan), QLineEdit::Normal,
                                               QString(), &ok);
    if (!ok) {
      status_->setText(tr("rejection cancelled"));
      return false;
    }
    comment = text;
  }
  return give_verdict(verdict_now(ScanStatus::Rejected, review_user_, comment->toStdString()));
}

bool MainWindow::give_verdict(const ScanVerdict& verdict) {
  const uint32_t frame = frame_of_scan(*sequence(), current_scan());
  const bool saved = review_panel_->set_verdict(frame, verdict);
  show_scan_statuses();
  status_->setText(tr("scan %1 %2 by %3%4")
                       .arg(QString::fromStdString(layout::frame_name(frame)), scan_status_name(verdict.status),
                            QString::fromStdString(verdict.user), saved ? QString() : tr(" (not written: see the message)")));
  return saved;
}

bool MainWindow::next_unreviewed() {
  if (!can_review()) return false;
  const int n = static_cast<int>(sequence()->size());
  for (int d = 1; d <= n; ++d) {
    const int s = (current_scan() + d) % n;
    if (!in_review_sample(s)) continue;
    if (review_panel_->progress().verdict(frame_of_scan(*sequence(), s)).status == ScanStatus::Unreviewed) {
      show_scan(s);
      return true;
    }
  }
  status_->setText(review_sample_.empty() ? tr("every scan is reviewed") : tr("every scan of the sample is reviewed"));
  return false;
}

bool MainWindow::set_review_sample(double percent, uint64_t seed) {
  if (!can_review()) return false;
  review_sample_.clear();
  try {
    std::vector<std::string> stems;
    for (size_t i = 0; i < sequence()->size(); ++i) stems.push_back(layout::frame_name(sequence()->frame(i)));
    for (const std::string& stem : review_sample(stems, percent, seed))
      review_sample_.insert(static_cast<int>(*sequence()->index_of_frame(static_cast<uint32_t>(std::stoul(stem)))));
  } catch (const std::exception& e) {
    report(tr("Choosing the sample"), QString::fromStdString(e.what()));
    return false;
  }
  show_scan_statuses();
  show_scan(*review_sample_.begin());
  status_->setText(tr("reviewing a sample of %1 scans (%2 %, seed %3)").arg(review_sample_.size()).arg(percent).arg(seed));
  return true;
}

void MainWindow::set_review_filter(ReviewFilter filter) {
  review_filter_ = filter;
  show_scan_statuses();
}

void MainWindow::record_activity(qint64 now_ms) {
  if (!sequence() || !session_->labels_dir() || current_scan() < 0) return;
  constexpr qint64 kLongestPause = 60'000;  // a longer one is time away, not review
  if (last_activity_ms_ >= 0 && now_ms > last_activity_ms_ && now_ms - last_activity_ms_ <= kLongestPause)
    pending_review_ms_ += now_ms - last_activity_ms_;
  last_activity_ms_ = now_ms;
}

void MainWindow::flush_review_time() {
  last_activity_ms_ = -1;  // the next scan's time starts with its first action
  if (pending_review_ms_ <= 0 || !sequence() || !session_->labels_dir() || current_scan() < 0) {
    pending_review_ms_ = 0;
    return;
  }
  review_panel_->add_seconds(frame_of_scan(*sequence(), current_scan()), static_cast<double>(pending_review_ms_) / 1000);
  pending_review_ms_ = 0;
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type t = event->type();
  if ((t == QEvent::KeyPress || t == QEvent::MouseButtonPress || t == QEvent::Wheel) && isActiveWindow())
    record_activity(QDateTime::currentMSecsSinceEpoch());
  return QMainWindow::eventFilter(watched, event);
}

bool MainWindow::in_review_sample(int scan) const { return review_sample_.empty() || review_sample_.count(scan); }

void MainWindow::show_scan_statuses() {
  QListWidget* list = sequence_panel_->list();
  if (!sequence()) return;
  for (int row = 0; row < list->count() && row < static_cast<int>(sequence()->size()); ++row) {
    QListWidgetItem* item = list->item(row);
    const ScanVerdict v = review_panel_->progress().verdict(frame_of_scan(*sequence(), row));
    if (v.status == ScanStatus::Accepted) {
      item->setIcon(style()->standardIcon(QStyle::SP_DialogApplyButton));
      item->setToolTip(tr("accepted by %1, %2").arg(QString::fromStdString(v.user), QString::fromStdString(v.when)));
    } else if (v.status == ScanStatus::Rejected) {
      item->setIcon(style()->standardIcon(QStyle::SP_DialogCancelButton));
      item->setToolTip(tr("rejected by %1, %2: %3")
                           .arg(QString::fromStdString(v.user), QString::fromStdString(v.when), QString::fromStdString(v.comment)));
    } else {
      item->setIcon(QIcon());
    }
    const bool shown = review_filter_ == ReviewFilter::All ||
                       (review_filter_ == ReviewFilter::Unreviewed && v.status == ScanStatus::Unreviewed) ||
                       (review_filter_ == ReviewFilter::Rejected && v.status == ScanStatus::Rejected);
    item->setHidden(!in_review_sample(row) || !shown);
  }
}

}  // namespace wildocc
