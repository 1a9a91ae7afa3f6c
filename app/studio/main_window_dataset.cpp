// Opening what the studio shows: a sequence, a dataset root and its sequence
// chooser, a labels folder (one sequence's, or a whole dataset's OUT/<seq>/),
// a folder to compare with. Each goes through the session's unsaved-edits
// rule first and leaves what was open as it was when it fails.
#include <QComboBox>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QToolBar>

#include "app/studio/actions/action_registry.h"
#include "app/studio/jobs/offocc_controller.h"
#include "app/studio/jobs/pipeline_controller.h"
#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "app/studio/session/scan_cache.h"
#include "app/studio/panels/class_panel.h"
#include "app/studio/panels/review_panel.h"
#include "app/studio/panels/sequence_panel.h"
#include "app/studio/session/studio_session.h"
#include "core/metrics/per_scan_scores.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

void MainWindow::build_dataset_bar() {
  dataset_bar_ = addToolBar(tr("Dataset"));
  dataset_bar_->setObjectName("dataset");
  dataset_bar_->addWidget(new QLabel(tr(" Sequence: "), dataset_bar_));
  sequence_chooser_ = new QComboBox(dataset_bar_);
  sequence_chooser_->setObjectName("sequence_chooser");
  sequence_chooser_->setToolTip(tr("The sequences of the dataset root (or of its split)"));
  dataset_bar_->addWidget(sequence_chooser_);
  connect(sequence_chooser_, qOverload<int>(&QComboBox::activated), this, [this](int index) {
    try {
      if (switch_sequence(index, true) &&
          session_->dataset()) {  // refused or failed: the chooser shows the open one
        const QSignalBlocker block(sequence_chooser_);
        sequence_chooser_->setCurrentIndex(
            sequence_chooser_->findText(QString::fromStdString(sequence()->name()), Qt::MatchStartsWith));
      }
    } catch (const std::exception& e) {
      report(tr("Opening the sequence"), QString::fromStdString(e.what()));
    }
  });
  dataset_bar_->hide();
  connect(pipeline_, &PipelineController::generated, this, &MainWindow::open_generated);
  connect(pipeline_, &PipelineController::failed, this, [this](const QString& message, bool cancelled) {
    status_->setText(message);
    if (!cancelled) notify(tr("Generation failed"), message);
  });
}

void MainWindow::open_generated(const QString& folder) {
  if (editor_->dirty()) {  // edited while the job ran: keep the edits, leave the result for later
    status_->setText(tr("ground truth of this window is in %1; not opened, to keep your unsaved edits "
                        "(save, then open it)")
                         .arg(folder));
    return;
  }
  // Interactive: the folder's crash journals are offered back here too (never deleted unasked).
  if (auto error = open_labels(folder, true)) return status_->setText(*error);
  world_folder_.reset();
  update_world_layers();
  status_->setText(tr("ground truth of this window in %1").arg(folder));
}

std::optional<QString> MainWindow::refused(const QString& title, const QString& message, bool interactive) {
  status_->setText(message);
  if (interactive) QMessageBox::critical(this, title, message);
  return message;
}

void MainWindow::set_labels_format(std::optional<OccupancyFormat> format) {
  session_->set_forced_labels_format(format);
}
void MainWindow::set_calibration_roots(std::vector<fs::path> roots) {
  session_->set_calibration_roots(std::move(roots));
}

std::optional<QString> MainWindow::open_sequence(const QString& folder, bool interactive,
                                                 const QString& sequence_name) {
  const std::string text = folder.toStdString();
  if (is_sequence_folder(text)) {
    if (auto error = open_single_sequence(folder, interactive)) return error;
    session_->close_dataset();
    dataset_bar_->hide();
    return std::nullopt;
  }
  if (!settle_unsaved_edits(interactive)) return tr("cancelled: unsaved edits (save or discard them first)");
  const DatasetSelection* selection = nullptr;
  try {
    selection = &session_->open_dataset(text);
  } catch (const std::exception& e) {
    return refused(tr("Cannot open sequence"), QString::fromStdString(e.what()), interactive);
  }
  int chosen = -1;
  for (size_t i = 0; i < selection->sequences.size(); ++i)
    if (QString::fromStdString(selection->sequences[i].name) == sequence_name ||
        (sequence_name.isEmpty() && chosen < 0))
      chosen = static_cast<int>(i);
  if (chosen < 0)
    return refused(tr("Cannot open sequence"),
                   tr("%1: no sequence %2 in the dataset").arg(folder, sequence_name), interactive);
  sequence_chooser_->clear();
  for (const auto& s : selection->sequences) {
    const QString name = QString::fromStdString(s.name);
    sequence_chooser_->addItem(s.frames ? tr("%1 (%2 scans of the split)").arg(name).arg(s.frames->size())
                                        : name);
  }
  dataset_bar_->show();
  return switch_sequence(chosen, interactive);
}

QStringList MainWindow::dataset_sequences() const {
  QStringList names;
  if (session_->dataset())
    for (const auto& s : session_->dataset()->sequences) names << QString::fromStdString(s.name);
  return names;
}

std::optional<QString> MainWindow::switch_sequence(int index, bool interactive) {
  const DatasetSelection* dataset = session_->dataset();
  if (!dataset || index < 0 || index >= static_cast<int>(dataset->sequences.size()))
    return tr("no sequence %1 in the dataset").arg(index);
  const auto& s = dataset->sequences[static_cast<size_t>(index)];
  const auto labels = session_->dataset_labels();
  if (auto error = open_single_sequence(QString::fromStdString(s.folder.string()), interactive)) return error;
  sequence_chooser_->setCurrentIndex(index);
  // The first scan of the split, when the dataset was opened with one.
  if (s.frames && !s.frames->empty())
    if (auto first = sequence()->index_of_frame(*s.frames->begin())) show_scan(static_cast<int>(*first));
  if (!labels) return std::nullopt;
  session_->set_dataset_labels(labels);
  if (fs::is_directory(*labels / s.name))
    return open_labels_folder(QString::fromStdString((*labels / s.name).string()), interactive);
  return tr("%1: no labels for sequence %2")
      .arg(QString::fromStdString(labels->string()), QString::fromStdString(s.name));
}

std::optional<QString> MainWindow::open_single_sequence(const QString& folder, bool interactive) {
  if (!settle_unsaved_edits(interactive)) return tr("cancelled: unsaved edits (save or discard them first)");
  flush_review_time();
  try {
    session_->open_sequence(folder.toStdString());
  } catch (const std::exception& e) {
    return refused(tr("Cannot open sequence"), QString::fromStdString(e.what()), interactive);
  }
  after_sequence_opened(folder);
  return std::nullopt;
}

void MainWindow::after_sequence_opened(const QString& folder) {
  scan_cache_->reset(*sequence());
  class_panel_->set_grid(session_->grid_spec());
  clip_panel_->set_grid(session_->grid_spec());
  review_panel_->set_folder(std::nullopt);
  offocc_->clear();
  QSettings settings;
  settings.setValue("last_sequence", folder);
  QStringList recent = recent_sequences();
  recent.removeAll(folder);
  recent.prepend(folder);
  settings.setValue("recent_sequences", QVariant(recent.mid(0, 8)));
  update_recent_menu();
  world_folder_.reset();
  compare_world_folder_.reset();
  QStringList names;
  for (size_t i = 0; i < sequence()->size(); ++i)
    names << QString::fromStdString(layout::frame_name(sequence()->frame(i)));
  sequence_panel_->set_scans(names);
  if (sequence()->size() > 0) show_scan(0);
  update_title();
  actions_->update_enabled();
}

std::optional<QString> MainWindow::open_labels(const QString& folder, bool interactive) {
  const fs::path dir = folder.toStdString();
  // A dataset's labels: one folder per sequence, the open one's shown.
  if (session_->dataset() && sequence() && !fs::exists(dir / "grid.yaml") &&
      fs::is_directory(dir / sequence()->name())) {
    if (auto error =
            open_labels_folder(QString::fromStdString((dir / sequence()->name()).string()), interactive))
      return error;
    session_->set_dataset_labels(dir);
    return std::nullopt;
  }
  if (auto error = open_labels_folder(folder, interactive)) return error;
  session_->set_dataset_labels(std::nullopt);
  return std::nullopt;
}

std::optional<QString> MainWindow::open_labels_folder(const QString& folder, bool interactive) {
  // A folder that cannot be opened is said so before any question about unsaved edits.
  try {
    StudioSession::check_labels(folder.toStdString());
  } catch (const std::exception& e) {
    return refused(tr("Cannot open labels"), QString::fromStdString(e.what()), interactive);
  }
  if (!settle_unsaved_edits(interactive)) return tr("cancelled: unsaved edits (save or discard them first)");
  flush_review_time();  // into the folder it was spent on
  try {
    session_->open_labels(folder.toStdString());
  } catch (const std::exception& e) {
    return refused(tr("Cannot open labels"), QString::fromStdString(e.what()), interactive);
  }
  world_folder_.reset();
  after_labels_opened(interactive);
  return std::nullopt;
}

void MainWindow::show_per_scan_scores() {
  QStringList notes;
  try {
    const auto csv = session_->labels_dir() ? find_per_scan_csv(*session_->labels_dir()) : std::nullopt;
    if (csv && sequence()) {
      const PerScanScores scores = read_per_scan_csv(*csv);
      for (size_t i = 0; i < sequence()->size(); ++i)
        notes << QString::fromStdString(scores.summary(sequence()->name(), layout::frame_name(sequence()->frame(i))));
    }
  } catch (const std::exception& e) {
    report(tr("Reading the per-scan scores"), QString::fromStdString(e.what()));
  }
  sequence_panel_->set_notes(notes);
}

void MainWindow::after_labels_opened(bool interactive) {
  try {
    review_panel_->set_folder(session_->labels_dir());
  } catch (const std::exception& e) {
    status_->setText(tr("review progress starts empty: %1").arg(QString::fromStdString(e.what())));
  }
  show_per_scan_scores();
  review_sample_.clear();
  show_scan_statuses();
  if (save_as_button_) save_as_button_->hide();
  LabelEditor::Resumed resumed;
  try {
    resumed = editor_->resume();  // the undo history now, the journals once asked
  } catch (const std::exception& e) {
    report(tr("Restoring the undo history"), QString::fromStdString(e.what()));
  }
  set_voxel_source(VoxelSource::Labels);  // the view holds this folder's grid and spec first: then the panels
  class_panel_->set_grid(session_->grid_spec());  // this folder's grid, not the last one's
  clip_panel_->set_grid(session_->grid_spec());
  if (!resumed.history.isEmpty()) status_->setText(resumed.history);
  if (interactive && resumed.pending > 0) offer_recovery(resumed);
  update_title();
  if (session_->read_only_reason()) {
    status_->setText(not_editable());
    if (interactive)
      notify(tr("Labels opened read-only"),
             not_editable() + tr(".\nThey show as they are on disk; nothing can edit them here."));
  } else if (session_->labels_folder_unwritable()) {
    status_->setText(
        tr("this labels folder cannot be written: edits are kept in memory; "
           "File › Save labels as… writes them to another folder"));
  }
  actions_->update_enabled();  // the editing actions follow whether the labels can be edited
}

std::optional<QString> MainWindow::open_compare_labels(const QString& folder, bool interactive) {
  try {
    session_->open_compare(folder.toStdString());
  } catch (const std::exception& e) {
    return refused(tr("Cannot open labels"), QString::fromStdString(e.what()), interactive);
  }
  compare_world_folder_.reset();
  set_compare(true);
  return std::nullopt;
}

}  // namespace wildocc
