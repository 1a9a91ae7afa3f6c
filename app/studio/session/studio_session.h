#pragma once
// What the studio has open — the sequence (or a dataset root and its chosen
// sequence), the labels folder being edited and its format, a second folder
// to compare with, the grid and the current scan — and the one rule for
// unsaved edits: every path that would replace the edited labels (another
// folder, another sequence, Pipeline › Generate, quit) asks settle_unsaved_edits
// first, so none can drop them. No widgets here; the window asks the questions
// through the prompt it installs.
#include <QObject>
#include <QString>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "app/studio/layers/voxel_layers.h"
#include "core/common/folder_lock.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "core/rellis/sequence.h"

namespace wildocc {

struct DatasetSelection;
class LabelEditor;

class StudioSession : public QObject {
  Q_OBJECT
 public:
  enum class Answer { Save, Discard, Cancel };
  StudioSession(LabelEditor& editor, QObject* parent = nullptr);
  ~StudioSession() override;

  // The question asked when unsaved edits would be replaced (the window's
  // Save / Discard / Cancel box). Without a prompt, or when not interactive,
  // the edits are kept and the operation refused.
  void set_prompt(std::function<Answer(size_t dirty_scans)> prompt) { prompt_ = std::move(prompt); }
  // True when the open labels may be replaced: nothing unsaved, or saved, or
  // discarded on the user's word. `save` writes them (and reports its own failure).
  bool settle_unsaved_edits(bool interactive, const std::function<bool()>& save);

  // Opening. Each throws (DataError, std::exception) and then leaves what was
  // open as it was; the caller settles unsaved edits first.
  void open_sequence(const std::filesystem::path& folder);
  // A dataset root or ROOT@split: returns the selection; open_dataset_sequence opens one of it.
  const DatasetSelection& open_dataset(const std::string& text);
  void open_dataset_sequence(size_t index);
  void close_dataset();
  // Takes the folder's lock (core/common/folder_lock.h). When another process
  // (a second studio, `wildocc generate`) holds it, the labels open read-only:
  // they show, nothing can edit them, and read_only_holder() says who holds
  // them. When a writable folder cannot be locked at all (NFS without locks)
  // they open read-only too, and read_only_reason() says why: two editors
  // without a lock would overwrite each other's saves. A folder nobody can
  // write is not locked and stays editable: its edits go out by Save labels as….
  void open_labels(const std::filesystem::path& folder);
  // Throws what open_labels would for a folder that is missing or whose grid.yaml is malformed.
  static void check_labels(const std::filesystem::path& folder);
  void open_compare(const std::filesystem::path& folder);
  // The labels being edited now live in `folder` (after Save As).
  // `lock`: the new folder's, taken before anything was written there.
  void relocate_labels(const std::filesystem::path& folder, FolderLock lock);
  const std::optional<LockHolder>& read_only_holder() const { return read_only_holder_; }
  // Why the labels cannot be edited (held by another, or no lock to be had); empty when they can.
  const std::optional<std::string>& read_only_reason() const { return read_only_reason_; }
  // The open folder cannot be written (no lock taken); edits leave it by Save As.
  bool labels_folder_unwritable() const { return labels_unwritable_; }
  void set_dataset_labels(std::optional<std::filesystem::path> root) { dataset_labels_ = std::move(root); }

  const Sequence* sequence() const { return sequence_ ? &*sequence_ : nullptr; }
  const Sequence& seq() const;  // throws when none is open
  const DatasetSelection* dataset() const { return dataset_.get(); }
  const std::optional<std::filesystem::path>& dataset_labels() const { return dataset_labels_; }
  const std::optional<std::filesystem::path>& labels_dir() const { return labels_dir_; }
  const std::optional<std::filesystem::path>& compare_dir() const { return compare_dir_; }
  OccupancyFormat labels_format() const { return labels_format_; }
  const GridSpec& grid_spec() const { return grid_spec_; }
  int current_scan() const { return current_; }
  void set_current_scan(int scan) { current_ = scan; }
  bool has_scan() const {
    return sequence_ && current_ >= 0 && current_ < static_cast<int>(sequence_->size());
  }
  LabelEditor& editor() const { return editor_; }
  // The current scan has an editable labels file.
  bool editable() const;

  void set_forced_labels_format(std::optional<OccupancyFormat> format) { forced_format_ = format; }
  void set_calibration_roots(std::vector<std::filesystem::path> roots) {
    open_options_.calib_roots = std::move(roots);
  }

  // The file a layer reads for the current scan (truth .npz, labels .npy).
  std::optional<std::filesystem::path> grid_file(VoxelSource source) const;
  // The current scan's grid of Truth or Labels (the edited one when the
  // editor has it); nullopt when there is no file. Throws on unreadable files.
  std::optional<OccupancyGrid> read_grid(VoxelSource source) const;
  // The second view's grid: the compare folder's, else the truth.
  std::optional<OccupancyGrid> read_compare_grid() const;
  // What a prediction is scored against: the edited labels, else the truth.
  std::optional<OccupancyGrid> reference_grid(size_t scan) const;
  // The studio's cache of generated ground truth for this sequence.
  QString cache_folder() const;

 signals:
  void sequence_opened();
  void labels_opened();

 private:
  void take_labels_lock(const std::filesystem::path& folder);
  LabelEditor& editor_;
  std::function<Answer(size_t)> prompt_;
  std::optional<Sequence> sequence_;
  std::unique_ptr<DatasetSelection> dataset_;
  std::optional<std::filesystem::path> dataset_labels_, labels_dir_, compare_dir_;
  std::optional<FolderLock> labels_lock_;
  std::optional<LockHolder> read_only_holder_;
  std::optional<std::string> read_only_reason_;
  bool labels_unwritable_ = false;
  GridSpec sequence_grid_spec_;  // the sequence's own (its wildocc_truth/grid.yaml, else the paper's)
  std::optional<OccupancyFormat> forced_format_;
  OccupancyFormat labels_format_ = OccupancyFormat::WildOcc, compare_format_ = OccupancyFormat::WildOcc;
  SequenceOpenOptions open_options_;
  GridSpec grid_spec_;
  int current_ = -1;
};

}  // namespace wildocc
