#pragma once
// The Review queue dock: the current scan's voxels whose KNN vote was least
// sure, walked with [ and ] (each voxel landed on counts as skipped) and
// settled with Return (done). Done / skipped marks are kept per labels folder
// in DIR/.wildocc/review.json (core/editing/review_progress.h), so they survive
// a restart and a change of folder.
#include <QWidget>
#include <filesystem>
#include <optional>
#include <set>
#include <vector>

#include "core/editing/review_progress.h"
#include "core/editing/review_queue.h"
#include "core/formats/vote_side_file.h"
#include "core/grid/grid_spec.h"

class QLabel;
class QListWidget;

namespace wildocc {

class ReviewPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReviewPanel(QWidget* parent = nullptr);

  // The folder whose progress is read and kept; nullopt keeps none. Throws
  // DataError for an unreadable review.json (the progress then starts empty
  // and the file is left as it is until the next mark).
  void set_folder(const std::optional<std::filesystem::path>& labels_dir);
  // The progress so far is kept in `labels_dir` from now on (Save As).
  void keep_in(const std::filesystem::path& labels_dir);
  // The queue of one scan: rows of its vote under the threshold.
  void set_scan(uint32_t frame, const std::optional<VoteSideFile>& vote, const GridSpec& spec);
  void clear_scan();
  void set_threshold(double threshold);
  double threshold() const { return threshold_; }

  size_t size() const { return queue_.size(); }
  size_t done_count() const;
  size_t skipped_count() const;
  size_t reviewed_count() const { return done_count() + skipped_count(); }
  std::optional<VoxelIndex> current() const;
  // Moves by `delta` (the voxel landed on is skipped unless done).
  void step(int delta);
  // The current voxel is done; moves to the next.
  void mark_done();
  const ReviewProgress& progress() const { return progress_; }
  // A scan's verdict in the campaign (accept / reject), kept in the same
  // review.json as the voxel marks (one owner for the file); false and
  // progress_not_saved when it cannot be written (the verdict stays here).
  bool set_verdict(uint32_t frame, const ScanVerdict& verdict);
  // Active review time spent on a scan, added to what the file holds.
  bool add_seconds(uint32_t frame, double seconds);

 signals:
  void voxel_chosen(const VoxelIndex& voxel);
  // Writing review.json failed; the marks stay in memory and are tried again at the next mark.
  void progress_not_saved(const QString& message);

 private:
  void rebuild();
  void mark(ReviewMark mark);
  void update_label();
  bool save_progress();

  std::optional<std::filesystem::path> folder_;
  ReviewProgress progress_;
  // Scans whose marks, verdict or time this studio changed: its share of the
  // review file that other labellers of the folder write too.
  std::set<uint32_t> touched_;
  uint32_t frame_ = 0;
  std::optional<VoteSideFile> vote_;
  GridSpec spec_;
  std::vector<ReviewItem> queue_;
  int position_ = -1;
  double threshold_ = 0.6;
  QListWidget* list_ = nullptr;
  QLabel* label_ = nullptr;
};

}  // namespace wildocc
