#include "app/studio/panels/review_panel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>

namespace wildocc {

ReviewPanel::ReviewPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* threshold_label = new QLabel(tr("vote confidence below %1").arg(threshold_, 0, 'f', 2), this);
  auto* threshold = new QSlider(Qt::Horizontal, this);
  threshold->setRange(5, 100);
  threshold->setValue(static_cast<int>(threshold_ * 100));
  threshold->setFocusPolicy(Qt::NoFocus);
  connect(threshold, &QSlider::valueChanged, this, [this, threshold_label](int v) {
    threshold_label->setText(tr("vote confidence below %1").arg(v / 100.0, 0, 'f', 2));
    set_threshold(v / 100.0);
  });
  list_ = new QListWidget(this);
  list_->setFocusPolicy(Qt::NoFocus);
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row != position_) step(row - position_);
  });
  label_ = new QLabel(this);
  auto* buttons = new QWidget(this);
  auto* h = new QHBoxLayout(buttons);
  h->setContentsMargins(0, 0, 0, 0);
  auto* previous = new QPushButton(tr("[ previous"), buttons);
  auto* done = new QPushButton(tr("done ↵"), buttons);
  auto* next = new QPushButton(tr("next ]"), buttons);
  for (QPushButton* b : {previous, done, next}) {
    b->setFocusPolicy(Qt::NoFocus);
    h->addWidget(b);
  }
  connect(previous, &QPushButton::clicked, this, [this] { step(-1); });
  connect(done, &QPushButton::clicked, this, &ReviewPanel::mark_done);
  connect(next, &QPushButton::clicked, this, [this] { step(+1); });
  layout->addWidget(threshold_label);
  layout->addWidget(threshold);
  layout->addWidget(list_, 1);
  layout->addWidget(label_);
  layout->addWidget(buttons);
  update_label();
}

void ReviewPanel::set_folder(const std::optional<std::filesystem::path>& labels_dir) {
  folder_ = labels_dir;
  progress_ = {};
  touched_.clear();
  clear_scan();
  if (folder_) progress_ = read_review_progress(review_progress_path(*folder_));
}

void ReviewPanel::keep_in(const std::filesystem::path& labels_dir) {
  folder_ = labels_dir;
  for (const auto& entry : progress_.scans()) touched_.insert(entry.first);  // the new folder's file is ours alone
  for (const auto& entry : progress_.verdicts()) touched_.insert(entry.first);
  for (const auto& entry : progress_.times()) touched_.insert(entry.first);
  save_progress();
}

void ReviewPanel::set_scan(uint32_t frame, const std::optional<VoteSideFile>& vote, const GridSpec& spec) {
  frame_ = frame;
  vote_ = vote;
  spec_ = spec;
  rebuild();
}

void ReviewPanel::clear_scan() {
  vote_.reset();
  rebuild();
}

void ReviewPanel::set_threshold(double threshold) {
  threshold_ = threshold;
  rebuild();
}

void ReviewPanel::rebuild() {
  queue_ = vote_ ? low_confidence_voxels(vote_->rows, vote_->confidence, static_cast<float>(threshold_))
                 : std::vector<ReviewItem>{};
  position_ = -1;
  const QSignalBlocker block(list_);
  list_->clear();
  for (const ReviewItem& item : queue_) {
    const VoxelIndex v = spec_.unravel(item.voxel);
    const ReviewMark m = progress_.mark_of(frame_, item.voxel);
    list_->addItem(
        tr("(%1, %2, %3)  confidence %4").arg(v[0]).arg(v[1]).arg(v[2]).arg(item.confidence, 0, 'f', 2) +
        (m == ReviewMark::Done      ? tr("  · done")
         : m == ReviewMark::Skipped ? tr("  · skipped")
                                    : QString()));
  }
  update_label();
}

size_t ReviewPanel::done_count() const {
  return static_cast<size_t>(std::count_if(queue_.begin(), queue_.end(), [&](const ReviewItem& r) {
    return progress_.mark_of(frame_, r.voxel) == ReviewMark::Done;
  }));
}

size_t ReviewPanel::skipped_count() const {
  return static_cast<size_t>(std::count_if(queue_.begin(), queue_.end(), [&](const ReviewItem& r) {
    return progress_.mark_of(frame_, r.voxel) == ReviewMark::Skipped;
  }));
}

std::optional<VoxelIndex> ReviewPanel::current() const {
  if (position_ < 0 || position_ >= static_cast<int>(queue_.size())) return std::nullopt;
  return spec_.unravel(queue_[static_cast<size_t>(position_)].voxel);
}

void ReviewPanel::step(int delta) {
  if (queue_.empty()) return;
  position_ = std::clamp(position_ + delta, 0, static_cast<int>(queue_.size()) - 1);
  if (progress_.mark_of(frame_, queue_[static_cast<size_t>(position_)].voxel) == ReviewMark::None)
    mark(ReviewMark::Skipped);
  {
    const QSignalBlocker block(list_);
    list_->setCurrentRow(position_);
  }
  update_label();
  emit voxel_chosen(*current());
}

void ReviewPanel::mark_done() {
  if (position_ < 0) step(+1);  // nothing current yet: land on the first
  if (position_ < 0) return;
  mark(ReviewMark::Done);
  if (position_ + 1 < static_cast<int>(queue_.size())) step(+1);
  update_label();
}

void ReviewPanel::mark(ReviewMark mark) {
  progress_.mark(frame_, queue_[static_cast<size_t>(position_)].voxel, mark);
  touched_.insert(frame_);
  if (QListWidgetItem* item = list_->item(position_)) {
    const QString text = item->text().section("  ·", 0, 0);
    item->setText(text + (mark == ReviewMark::Done ? tr("  · done") : tr("  · skipped")));
  }
  save_progress();
}

bool ReviewPanel::set_verdict(uint32_t frame, const ScanVerdict& verdict) {
  progress_.set_verdict(frame, verdict);
  touched_.insert(frame);
  return save_progress();
}

bool ReviewPanel::add_seconds(uint32_t frame, double seconds) {
  progress_.add_seconds(frame, seconds);
  touched_.insert(frame);
  return save_progress();
}

bool ReviewPanel::save_progress() {
  if (!folder_) return true;
  try {
    // Read, merged and written under the folder's guard: another labeller's verdicts on other scans stay.
    progress_ = merge_review_progress(*folder_, progress_, touched_);
    return true;
  } catch (const std::exception& e) {
    emit progress_not_saved(QString::fromStdString(e.what()));
    return false;
  }
}

void ReviewPanel::update_label() {
  const size_t done = done_count(), skipped = skipped_count();
  label_->setText(queue_.empty() ? tr("no voxels to review (generated labels with a _vote.npz)")
                                 : tr("done %1 · skipped %2 · remaining %3")
                                       .arg(done)
                                       .arg(skipped)
                                       .arg(queue_.size() - done - skipped));
}

}  // namespace wildocc
