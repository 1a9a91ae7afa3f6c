#include "app/studio/session/studio_session.h"

#include <unistd.h>
#include <QCryptographicHash>
#include <QStandardPaths>

#include "app/studio/label_editor.h"
#include "core/common/error.h"
#include "core/formats/labels_folder.h"
#include "core/ontology/ontology.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kTruthDir = "wildocc_truth";
}

StudioSession::StudioSession(LabelEditor& editor, QObject* parent) : QObject(parent), editor_(editor) {}
StudioSession::~StudioSession() = default;

bool StudioSession::settle_unsaved_edits(bool interactive, const std::function<bool()>& save) {
  if (!editor_.dirty()) return true;
  if (!interactive || !prompt_) return false;  // never dropped without the user's word
  switch (prompt_(editor_.dirty_scans().size())) {
    case Answer::Cancel:
      return false;
    case Answer::Save:
      return save();
    case Answer::Discard:
      editor_.discard_recovery();
      editor_.close();
      return true;
  }
  return false;
}

const Sequence& StudioSession::seq() const {
  if (!sequence_) throw Error("no sequence is open");
  return *sequence_;
}

void StudioSession::open_sequence(const fs::path& folder) {
  Sequence opened = Sequence::open(folder, Ontology::default_ontology(), open_options_);
  const fs::path grid_file = opened.root() / kTruthDir / "grid.yaml";
  GridSpec spec = fs::exists(grid_file) ? GridSpec::from_yaml_file(grid_file) : GridSpec::paper_default();
  // Nothing changes before both were read: a failure leaves the open sequence.
  editor_.close();
  sequence_.emplace(std::move(opened));
  grid_spec_ = spec;
  sequence_grid_spec_ = spec;
  labels_dir_.reset();
  labels_lock_.reset();
  read_only_holder_.reset();
  read_only_reason_.reset();
  labels_unwritable_ = false;
  compare_dir_.reset();
  current_ = -1;
  emit sequence_opened();
}

const DatasetSelection& StudioSession::open_dataset(const std::string& text) {
  auto selection = std::make_unique<DatasetSelection>(select_dataset(text, open_options_));
  dataset_ = std::move(selection);
  dataset_labels_.reset();
  return *dataset_;
}

void StudioSession::open_dataset_sequence(size_t index) {
  if (!dataset_ || index >= dataset_->sequences.size())
    throw Error("no sequence " + std::to_string(index) + " in the dataset");
  open_sequence(dataset_->sequences[index].folder);
}

void StudioSession::close_dataset() {
  dataset_.reset();
  dataset_labels_.reset();
}

void StudioSession::check_labels(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw Error(folder.string() + ": folder does not exist");
  read_labels_folder(folder);
}

void StudioSession::open_labels(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw Error(folder.string() + ": folder does not exist");
  const LabelsFolder recorded =
      read_labels_folder(folder);  // throws for a malformed grid.yaml: nothing changed yet
  take_labels_lock(folder);
  labels_dir_ = folder;
  labels_format_ = forced_format_.value_or(recorded.format.value_or(OccupancyFormat::WildOcc));
  // wildocc-v1 files carry their own grid (raw os1 frame); they are read into
  // the sequence's grid, the same voxels in the ego frame.
  // A folder without a recorded grid is on the sequence's, never on the last folder's.
  grid_spec_ =
      labels_format_ != OccupancyFormat::WildOccV1 && recorded.grid ? *recorded.grid : sequence_grid_spec_;
  // Held shared (several labellers, each scan locked as it is edited) when the lock was taken.
  if (sequence_ && !read_only_reason_)
    editor_.open(*sequence_, folder, grid_spec_, labels_format_, labels_lock_.has_value());
  if (read_only_reason_) editor_.close();
  emit labels_opened();
}

namespace {
bool folder_writable(const fs::path& folder) {
  return ::access(folder.c_str(), W_OK) == 0;
}
}  // namespace

void StudioSession::take_labels_lock(const fs::path& folder) {
  labels_lock_.reset();
  read_only_holder_.reset();
  read_only_reason_.reset();
  labels_unwritable_ = false;
  if (!folder_writable(folder)) {  // nobody can save here, so nobody needs keeping out
    labels_unwritable_ = true;
    return;
  }
  LockHolder holder;
  try {
    labels_lock_ = FolderLock::try_acquire(folder, "wildocc-studio", &holder, LockMode::Shared);
  } catch (const DataError& e) {  // writable, yet no lock: editing would race a second editor's saves
    read_only_reason_ = std::string("no lock can be had on this folder: ") + e.what();
    return;
  }
  if (!labels_lock_) {
    read_only_holder_ = holder;
    read_only_reason_ = "the labels folder is in use by " + holder.describe();
  }
}

void StudioSession::relocate_labels(const fs::path& folder, FolderLock lock) {
  labels_lock_ = std::move(lock);
  read_only_holder_.reset();
  read_only_reason_.reset();
  labels_unwritable_ = false;
  labels_dir_ = folder;
}

void StudioSession::open_compare(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw Error(folder.string() + ": folder does not exist");
  compare_format_ =
      forced_format_.value_or(read_labels_folder(folder).format.value_or(OccupancyFormat::WildOcc));
  compare_dir_ = folder;
}

bool StudioSession::editable() const {
  return has_scan() && editor_.is_open() && editor_.has_file(static_cast<size_t>(current_));
}

std::optional<fs::path> StudioSession::grid_file(VoxelSource source) const {
  if (!has_scan()) return std::nullopt;
  const std::string frame = layout::frame_name(sequence_->frame(static_cast<size_t>(current_)));
  if (source == VoxelSource::Truth) return sequence_->root() / kTruthDir / (frame + ".npz");
  if (source == VoxelSource::Labels && labels_dir_) return *labels_dir_ / (frame + ".npy");
  return std::nullopt;
}

std::optional<OccupancyGrid> StudioSession::read_grid(VoxelSource source) const {
  if (source == VoxelSource::Labels && editable()) return editor_.grid(static_cast<size_t>(current_));
  const auto file = grid_file(source);
  if (!file || !fs::exists(*file)) return std::nullopt;
  const OccupancyFormat format = source == VoxelSource::Labels ? labels_format_ : *guess_format(*file);
  return read_occupancy(*file, format, grid_spec_, sequence_->ontology());
}

std::optional<OccupancyGrid> StudioSession::read_compare_grid() const {
  if (!compare_dir_) return read_grid(VoxelSource::Truth);
  if (!has_scan()) return std::nullopt;
  const fs::path file =
      *compare_dir_ / (layout::frame_name(sequence_->frame(static_cast<size_t>(current_))) + ".npy");
  if (!fs::exists(file)) return std::nullopt;
  return read_occupancy(file, compare_format_, grid_spec_, sequence_->ontology());
}

std::optional<OccupancyGrid> StudioSession::reference_grid(size_t scan) const {
  if (editor_.is_open() && editor_.has_file(scan)) return editor_.grid(scan);
  if (!sequence_ || scan >= sequence_->size()) return std::nullopt;
  const fs::path file = sequence_->root() / kTruthDir / (layout::frame_name(sequence_->frame(scan)) + ".npz");
  if (!fs::exists(file)) return std::nullopt;
  return read_occupancy(file, *guess_format(file), grid_spec_, sequence_->ontology());
}

QString StudioSession::cache_folder() const {
  if (!sequence_) return {};
  // One folder per sequence path, in the user's cache.
  const QString root = QString::fromStdString(fs::absolute(sequence_->root()).lexically_normal().string());
  const QString key = QCryptographicHash::hash(root.toUtf8(), QCryptographicHash::Sha1).toHex().left(12);
  return QStandardPaths::writableLocation(QStandardPaths::CacheLocation) + "/generated/" +
         QString::fromStdString(sequence_->root().filename().string()) + "-" + key;
}

}  // namespace wildocc
