// Label editing in the window: saving (and Save As when the folder's journal
// cannot be written), the unsaved-edits prompt, crash recovery, the box and
// window edits, and keeping the view in step with each edit.
#include <QFileDialog>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>

#include "app/studio/actions/action_registry.h"
#include "app/studio/counted.h"
#include "app/studio/edit_tools.h"
#include "app/studio/jobs/offocc_controller.h"
#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "app/studio/panels/class_panel.h"
#include "app/studio/panels/review_panel.h"
#include "app/studio/session/studio_session.h"
#include "core/editing/prelabel.h"
#include "core/editing/voxel_selection.h"
#include "core/pipeline/generate.h"
#include "widgets/views/scene_view.h"

namespace wildocc {
namespace fs = std::filesystem;

bool MainWindow::settle_unsaved_edits(bool interactive) {
  edit_tools_->finish_stroke();
  return session_->settle_unsaved_edits(interactive, [this] { return save_labels(); });
}

bool MainWindow::save_labels(QString* error) {
  if (session_->read_only_reason()) {
    status_->setText(not_editable());
    if (error) *error = not_editable();
    return false;
  }
  try {
    const size_t scans = editor_->dirty_scans().size();
    editor_->save();
    status_->setText(tr("saved %1 to %2")
                         .arg(counted(scans, tr("edited scan"), tr("edited scans")))
                         .arg(QString::fromStdString(editor_->folder().value_or("").string())));
    return true;
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (error) *error = message;
    status_->setText(tr("not saved: %1 — your edits are still here").arg(message));
    notify(tr("Cannot save labels"),
           message + tr("\nYour edits are still here; the files on disk are the previous ones. "
                        "File › Save labels as… writes them to another folder."));
    return false;
  }
}

bool MainWindow::save_labels_as(const QString& folder, QString* error) {
  try {
    FolderLock lock = FolderLock::acquire(folder.toStdString(), "wildocc-studio",
                                          LockMode::Shared);  // before anything is written
    const size_t scans = editor_->save_as(folder.toStdString());
    // The copy is the folder being edited now; nothing is re-read.
    session_->relocate_labels(folder.toStdString(), std::move(lock));
    review_panel_->keep_in(folder.toStdString());
    status_->setText(
        tr("saved %1 to %2; editing there").arg(counted(scans, tr("scan"), tr("scans")), folder));
    if (save_as_button_) save_as_button_->hide();
    update_title();
    return true;
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (error) *error = message;
    status_->setText(tr("not saved to %1: %2 — your edits are still here").arg(folder, message));
    return false;
  }
}

void MainWindow::choose_save_as() {
  const QString folder =
      QFileDialog::getExistingDirectory(this, tr("Save the labels into another (empty) folder"));
  scene_view_->setFocus();  // keys go back to the 3D view
  if (!folder.isEmpty()) save_labels_as(folder);
}

// The journal protects unsaved edits against a crash; when it cannot be
// written the edits are still in memory, and the user is told once and
// offered another folder.
void MainWindow::on_journal_failed(const QString& message) {
  status_->setText(tr("Unsaved edits are NOT journaled (%1): they are kept in memory; save with Ctrl+S, "
                      "or Save labels as… another folder")
                       .arg(message));
  // Made on the first failure only: a button in the status bar, even hidden, makes it taller.
  if (!save_as_button_) {
    save_as_button_ = new QPushButton(tr("Save labels as…"), this);
    save_as_button_->setObjectName("save_as_offer");
    save_as_button_->setToolTip(
        tr("The journal cannot be written here: save every scan to another folder and edit there"));
    statusBar()->addPermanentWidget(save_as_button_);
    connect(save_as_button_, &QPushButton::clicked, this, [this] { choose_save_as(); });
  }
  save_as_button_->show();
}

// The window's half of LabelEditor::resume: the question. Asked once the
// window is on screen (the box names the window it restores into).
void MainWindow::offer_recovery(LabelEditor::Resumed resumed) {
  if (!isVisible()) {
    QTimer::singleShot(0, this, [this, resumed] { offer_recovery(resumed); });
    return;
  }
  auto choose = [this](size_t scans) -> std::optional<bool> {
    const auto answer =
        QMessageBox::question(this, tr("Restore unsaved edits?"),
                              tr("The studio stopped before saving edits of %1 in %2. Restore them?")
                                  .arg(counted(scans, tr("scan"), tr("scans")),
                                       QString::fromStdString(editor_->folder().value_or("").string())),
                              QMessageBox::Yes | QMessageBox::Discard, QMessageBox::Yes);
    return answer == QMessageBox::Yes;
  };
  try {
    editor_->resume_journals(choose, resumed);
  } catch (const std::exception& e) {
    report(tr("Restoring unsaved edits"), QString::fromStdString(e.what()));
    return;
  }
  if (resumed.restored > 0)
    status_->setText(
        tr("restored %1").arg(counted(resumed.restored, tr("edited voxel"), tr("edited voxels"))));
  if (!resumed.skipped.isEmpty())
    QMessageBox::warning(this, tr("Some edits were not restored"), resumed.skipped.join("\n"));
  scene_view_->setFocus();  // the keys go back to the 3D view
}

void MainWindow::update_edit_context() {
  const bool editable = source_ == VoxelSource::Labels && session_->editable();
  edit_tools_->set_context(
      editable ? std::optional<size_t>(current_scan()) : std::nullopt, session_->grid_spec(),
      [this] { return scene_view_->voxel_filter(); }, [this] { return class_panel_->lock_rules(); },
      editable ? QString() : not_editable());
}

void MainWindow::on_edited(size_t scan) {
  if (static_cast<int>(scan) != current_scan()) return;
  try {
    if (source_ == VoxelSource::Labels) {
      grid_ = editor_->grid(scan);  // a copy: the view keeps a pointer to grid_
      grid_loaded_ = true;
      hide_unobserved_voxels();
      scene_view_->show_voxels(&grid_, session_->grid_spec(), occupancy_palette(sequence()->ontology()));
      update_legend();
    } else if (source_ == VoxelSource::Edits || source_ == VoxelSource::Difference || source_ == VoxelSource::Causes ||
               source_ == VoxelSource::PredictionDiff || source_ == VoxelSource::Visibility) {  // the diff's labels (or reference) changed
      load_grid();
    }
  } catch (const std::exception& e) {
    report(tr("Showing the edit"), QString::fromStdString(e.what()));
  }
}

QString MainWindow::not_editable() const {
  if (const auto& why = session_->read_only_reason())
    return tr("read-only: %1").arg(QString::fromStdString(*why));
  return tr("box edits work on the generated labels layer (L) of an opened labels folder");
}

bool MainWindow::edit_box(bool clear) {
  if (source_ != VoxelSource::Labels || !session_->editable()) {
    status_->setText(not_editable());
    return false;
  }
  const auto [lo, hi] = clip_panel_->spun_box();
  const auto scan = static_cast<size_t>(current_scan());
  const uint8_t label = clear ? kEmpty : edit_tools_->label();
  return editor_->apply(
      {{scan, make_label_edit(editor_->grid(scan), select_box(session_->grid_spec(), lo, hi), label,
                              edit_tools_->rules(), true)}},
      clear ? tr("Clear box") : tr("Relabel box"));
}

bool MainWindow::accept_prediction_in_box() {
  if (source_ != VoxelSource::Labels || !session_->editable()) {
    status_->setText(not_editable());
    return false;
  }
  const auto [lo, hi] = clip_panel_->spun_box();
  return edit_tools_->accept_prediction_in_box(lo, hi);
}

// Edit › Pre-label from prediction: the shown scan's empty voxels the LiDAR
// never saw, not edited by hand, take OFFOcc's class (core/editing/prelabel.h),
// as one undo step with provenance "accepted prediction", journaled as any edit.
size_t MainWindow::prelabel_current_scan() {
  if (source_ != VoxelSource::Labels || !session_->editable() || !session_->has_scan()) {
    status_->setText(not_editable());
    return 0;
  }
  const auto scan = static_cast<size_t>(current_scan());
  const OccupancyGrid* predicted = offocc_->prediction(scan);
  const OccupancyGrid* masks = scan_masks();
  const std::vector<uint8_t>* observed = masks ? masks->mask("mask_lidar") : nullptr;
  if (!predicted || !observed) {
    status_->setText(!predicted ? tr("Pre-label: no OFFOcc prediction for this scan: Pipeline › Run OFFOcc (Ctrl+Shift+P), "
                                     "or --predictions DIR")
                                : tr("Pre-label: the labels have no mask_lidar for this scan (wildocc generate writes it): "
                                     "what the LiDAR saw is unknown, so nothing is filled"));
    return 0;
  }
  const OccupancyGrid& labels = editor_->grid(scan);
  const std::vector<uint8_t>& provenance = editor_->provenance(scan);
  VoxelEdit edit = prelabel_edit(labels, *observed, provenance, *predicted);
  const PrelabelKept kept = prelabel_kept(labels, *observed, provenance, *predicted);
  const size_t filled = edit.size();
  editor_->apply({{scan, std::move(edit)}}, tr("Pre-label from prediction: %1").arg(counted(filled, tr("voxel"), tr("voxels"))),
                 kAcceptedPrediction);
  status_->setText(tr("pre-labelled: %1 filled from the prediction (one undo step); kept as they were: %2 the LiDAR saw, "
                      "%3 edited by hand")
                       .arg(counted(filled, tr("voxel"), tr("voxels")))
                       .arg(kept.observed)
                       .arg(kept.hand));
  return filled;
}

size_t MainWindow::apply_last_edit_to_window(bool confirm) {
  if (!session_->editable() || !session_->labels_dir()) return 0;
  const auto scan = static_cast<size_t>(current_scan());
  const auto [first, last] = window_of_scan(*session_->labels_dir(), *sequence(), scan);
  LabelEditor::Preview preview = editor_->preview_propagation(scan, first, last, edit_tools_->rules());
  if (preview.edits.empty()) {
    status_->setText(tr("the last edit of this scan changes nothing in the other scans of its window"));
    return 0;
  }
  if (confirm &&
      QMessageBox::question(this, tr("Apply to window"),
                            tr("The last edit changes %1 in %2 of scans %3–%4. Apply?")
                                .arg(counted(preview.voxels, tr("voxel"), tr("voxels")))
                                .arg(counted(preview.edits.size(), tr("other scan"), tr("other scans")))
                                .arg(first)
                                .arg(last - 1)) != QMessageBox::Yes)
    return 0;
  const size_t voxels = preview.voxels, scans = preview.edits.size();
  editor_->apply(std::move(preview.edits), tr("Apply to window: %1 in %2")
                                               .arg(counted(voxels, tr("voxel"), tr("voxels")),
                                                    counted(scans, tr("scan"), tr("scans"))));
  status_->setText(
      tr("applied to the window: %1 in %2 (one undo step)")
          .arg(counted(voxels, tr("voxel"), tr("voxels")), counted(scans, tr("scan"), tr("scans"))));
  return voxels;
}

}  // namespace wildocc
