// Every action of the studio, declared once (app/studio/actions/action_registry.h).
// Ids are stable: they key the user's shortcut overrides (QSettings "shortcuts/<id>").
#include <QAction>
#include <QDialog>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QInputDialog>
#include <QMessageBox>
#include <QSettings>
#include <QTextBrowser>
#include <QUndoStack>
#include <QVBoxLayout>

#include "app/studio/actions/action_registry.h"
#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"

#include "wildocc_version.h"
#include "app/studio/panels/clip_panel.h"
#include "app/studio/panels/review_panel.h"
#include "app/studio/session/studio_session.h"
#include "core/ontology/ontology.h"
#include "widgets/jobs/background_job.h"
#include "widgets/views/scene_view.h"

namespace wildocc {

namespace {
QKeySequence key(int k) {
  return QKeySequence(k);
}
}  // namespace

void MainWindow::declare_actions() {
  declare_file_actions();
  declare_edit_actions();
  declare_view_actions();
  declare_pipeline_actions();
  actions_->add(
      {"help.shortcuts", tr("&Help"), tr("&Shortcuts"), {QKeySequence::HelpContents}, {}, "help-contents"},
      [this] { show_shortcuts(); });
  actions_->add({"help.about", tr("&Help"), tr("&About WildOcc Studio"), {}, {}, "help-about"},
                [this] { QMessageBox::about(this, tr("About WildOcc Studio"), about_text()); });
  actions_->build_menus(*menuBar());
  update_recent_menu();
}

void MainWindow::declare_file_actions() {
  const QString file = tr("&File");
  actions_->add({"file.open", file, tr("&Open sequence…"), {QKeySequence::Open}, {}, "document-open"},
                [this] {
                  const QString folder = QFileDialog::getExistingDirectory(
                      this, tr("Open RELLIS-3D sequence"), QSettings().value("last_sequence").toString());
                  if (!folder.isEmpty()) open_sequence(folder);
                });
  const auto has_sequence = [this] { return sequence() != nullptr; };
  actions_->add({"file.open_labels",
                 file,
                 tr("Open &labels folder…"),
                 {key(Qt::CTRL | Qt::SHIFT | Qt::Key_O)},
                 {},
                 {},
                 false,
                 {},
                 has_sequence},
                [this] {
                  const QString folder =
                      QFileDialog::getExistingDirectory(this, tr("Open a folder of WildOcc .npy grids"));
                  if (!folder.isEmpty()) open_labels(folder);
                });
  actions_->add(
      {"file.open_compare", file, tr("Open labels folder to &compare…"), {}, {}, {}, false, {}, has_sequence},
      [this] {
        const QString folder =
            QFileDialog::getExistingDirectory(this, tr("Open a second folder of WildOcc .npy grids"));
        if (!folder.isEmpty()) open_compare_labels(folder);
      });
  actions_->separator(file);
  // Greyed while the labels cannot be edited (none open, or read-only: held by another, no lock).
  actions_->add({"file.save",
                 file,
                 tr("&Save labels"),
                 {QKeySequence::Save},
                 {},
                 "document-save",
                 false,
                 {},
                 [this] { return editor_->is_open(); }},
                [this] { save_labels(); });
  actions_->add({"file.save_as",
                 file,
                 tr("Save labels &as…"),
                 {key(Qt::CTRL | Qt::SHIFT | Qt::Key_S)},
                 tr("Every scan of the folder, edited or not, into another folder; editing goes on there"),
                 "document-save-as",
                 false,
                 {},
                 [this] { return editor_->is_open(); }},
                [this] { choose_save_as(); });
  actions_->separator(file);
  actions_->add({"file.quit", file, tr("&Quit"), {QKeySequence::Quit}, {}, "application-exit"},
                [this] { close(); });
}

void MainWindow::declare_edit_actions() {
  const QString edit = tr("&Edit");
  // Ours, not the stack's createUndoAction(): they end a brush stroke in progress first (LabelEditor::undo).
  QUndoStack* stack = editor_->undo_stack();
  const auto can_undo = [stack] { return stack->canUndo(); };
  const auto can_redo = [stack] { return stack->canRedo(); };
  actions_->add({"edit.undo", edit, tr("&Undo"), {QKeySequence::Undo}, {}, "edit-undo", false, {}, can_undo},
                [this] { editor_->undo(); });
  actions_->add({"edit.redo",
                 edit,
                 tr("&Redo"),
                 {key(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), key(Qt::CTRL | Qt::Key_Y)},
                 {},
                 "edit-redo",
                 false,
                 {},
                 can_redo},
                [this] { editor_->redo(); });
  // The actions themselves as receivers: the connection ends with them, never on a half-destroyed window.
  connect(stack, &QUndoStack::canUndoChanged, actions_->find("edit.undo"), &QAction::setEnabled);
  connect(stack, &QUndoStack::canRedoChanged, actions_->find("edit.redo"), &QAction::setEnabled);
  actions_->separator(edit);
  for (QAction* tool : edit_tools_->tool_actions()) {
    // The tools are EditTools' own actions (one exclusive group); declared here for menus, F1 and overrides.
    const QString id = "edit.tool." + tool->text().remove('&').toLower().replace(' ', '_');
    actions_->adopt({id, edit + "/" + tr("&Tools"), tool->text(), tool->shortcuts(), tool->toolTip()}, tool);
  }
  int n = 0;
  for (const auto& cls : Ontology::default_ontology().occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore || n >= 9) continue;
    actions_->add({QString("edit.class.%1").arg(QString::fromStdString(cls.name)),
                   edit + "/" + tr("&Class"),
                   QString("&%1 %2").arg(n + 1).arg(QString::fromStdString(cls.name)),
                   {key(Qt::Key_1 + n)}},
                  [this, id = cls.id] { edit_tools_->set_label(id); });
    ++n;
  }
  actions_->separator(edit);
  const auto editable = [this] { return session_->editable(); };
  actions_->add({"edit.apply_to_window",
                 edit,
                 tr("Apply last edit to the &window…"),
                 {key(Qt::CTRL | Qt::SHIFT | Qt::Key_W)},
                 {},
                 {},
                 false,
                 {},
                 editable},
                [this] { apply_last_edit_to_window(true); });
  actions_->add({"edit.box_relabel", edit, tr("Relabel the clipping &box"), {}, {}, {}, false, {}, editable},
                [this] { edit_box(false); });
  actions_->add({"edit.box_accept",
                 edit,
                 tr("Accept the &prediction in the clipping box"),
                 {},
                 {},
                 {},
                 false,
                 {},
                 editable},
                [this] { accept_prediction_in_box(); });
  actions_->add({"edit.prelabel",
                 edit,
                 tr("Pre-&label from prediction"),
                 {},
                 {},
                 {},
                 false,
                 {},
                 editable},
                [this] { prelabel_current_scan(); });
  actions_->separator(edit);
  actions_->add(
      {"review.next", edit + "/" + tr("Re&view"), tr("Next uncertain voxel"), {key(Qt::Key_BracketRight)}},
      [this] { review_step(+1); });
  actions_->add({"review.previous",
                 edit + "/" + tr("Re&view"),
                 tr("Previous uncertain voxel"),
                 {key(Qt::Key_BracketLeft)}},
                [this] { review_step(-1); });
  actions_->add({"review.done",
                 edit + "/" + tr("Re&view"),
                 tr("Uncertain voxel done, next"),
                 {key(Qt::Key_Return), key(Qt::Key_Enter)}},
                [this] { review_panel_->mark_done(); });
}

void MainWindow::declare_view_actions() {
  const QString scans = tr("&Scans"), layers = tr("&Layers"), view = tr("&View");
  actions_->add(
      {"scans.next", scans, tr("&Next scan"), {key(Qt::Key_Right), key(Qt::Key_PageDown)}, {}, "go-next"},
      [this] { step(+1); });
  actions_->add({"scans.previous",
                 scans,
                 tr("&Previous scan"),
                 {key(Qt::Key_Left), key(Qt::Key_PageUp)},
                 {},
                 "go-previous"},
                [this] { step(-1); });
  actions_->add({"scans.first", scans, tr("&First scan"), {key(Qt::Key_Home)}, {}, "go-first"},
                [this] { show_scan(0); });
  actions_->add({"scans.last", scans, tr("&Last scan"), {key(Qt::Key_End)}, {}, "go-last"}, [this] {
    if (sequence()) show_scan(static_cast<int>(sequence()->size()) - 1);
  });
  actions_->add({"scans.play", scans, tr("&Play / pause"), {key(Qt::Key_Space)}, {}, "media-playback-start"},
                [this] { toggle_play(); });
  actions_->separator(scans);
  const auto has_labels = [this] { return session_->labels_dir().has_value(); };
  actions_->add({"scans.accept", scans, tr("&Accept scan"), {key(Qt::CTRL | Qt::Key_Return)},
                 tr("The scan passes review (its unsaved edits are saved first)"), "dialog-ok", false, {}, has_labels},
                [this] { accept_scan(); });
  actions_->add({"scans.reject", scans, tr("&Reject scan…"), {key(Qt::CTRL | Qt::Key_Backspace)},
                 tr("The scan fails review: a comment says why"), "dialog-cancel", false, {}, has_labels},
                [this] { reject_scan(); });
  actions_->add({"scans.next_unreviewed", scans, tr("Next &unreviewed scan"), {key(Qt::CTRL | Qt::Key_Right)}, {}, "go-next", false,
                 {}, has_labels},
                [this] { next_unreviewed(); });
  const QString show = scans + "/" + tr("Sho&w");
  QAction* all = actions_->add({"scans.show.all", show, tr("&All scans"), {}, {}, {}, true, "review filter"},
                               [this] { set_review_filter(ReviewFilter::All); });
  all->setChecked(true);
  actions_->add({"scans.show.unreviewed", show, tr("&Unreviewed scans"), {}, {}, {}, true, "review filter"},
                [this] { set_review_filter(ReviewFilter::Unreviewed); });
  actions_->add({"scans.show.rejected", show, tr("&Rejected scans"), {}, {}, {}, true, "review filter"},
                [this] { set_review_filter(ReviewFilter::Rejected); });
  actions_->add({"scans.sample", scans, tr("Review a &sample…"), {}, tr("Step only through a reproducible spot-check sample"), {},
                 false, {}, has_labels},
                [this] {
                  bool ok = false;
                  const double percent = QInputDialog::getDouble(this, tr("Review a sample"), tr("Percent of the scans:"), 5, 0.1, 100, 1, &ok);
                  if (!ok) return;
                  const int seed = QInputDialog::getInt(this, tr("Review a sample"), tr("Seed (the same seed, the same scans):"), 0, 0,
                                                        INT32_MAX, 1, &ok);
                  if (ok) set_review_sample(percent, static_cast<uint64_t>(seed));
                });

  QAction* points =
      actions_->add({"layers.points", layers, tr("Scan &points"), {key(Qt::Key_P)}, {}, {}, true},
                    [this](bool on) { scene_view_->set_points_visible(on); });
  points->setChecked(true);
  actions_->separator(layers);
  for (const auto& layer : voxel_layers()) {
    QAction* a = actions_->add(
        {"layers.voxels." + layer->id(), layers, layer->name(), {layer->key()}, {}, {}, true, "voxel layers"},
        [this, source = layer->source()] { set_voxel_source(source); });
    a->setChecked(layer->source() == source_);
  }
  actions_->separator(layers);
  QAction* overlay = actions_->add(
      {"layers.camera_points", layers, tr("Points on the camera &image"), {key(Qt::Key_O)}, {}, {}, true},
      [this](bool on) {
        overlay_ = on;
        update_overlay();
      });
  overlay->setChecked(true);
  actions_->separator(layers);
  const std::pair<QString, int> window_layers[] = {{tr("Window: &aggregated cloud"), Qt::Key_A},
                                                   {tr("Window: &ground mesh (coarse)"), Qt::Key_G},
                                                   {tr("Window: non-ground mesh (&fine)"), Qt::Key_F},
                                                   {tr("Window: &whole-scene mesh"), Qt::Key_W}};
  for (int l = 0; l < 4; ++l)
    actions_->add({QString("layers.window.%1").arg(l),
                   layers,
                   window_layers[l].first,
                   {key(window_layers[l].second)},
                   tr("needs a labels folder written with wildocc generate --save-intermediate"),
                   {},
                   true},
                  [this] { update_world_layers(); });
  actions_->separator(layers);
  QAction* guides = actions_->add(
      {"layers.guides", layers, tr("&Trajectory and camera frustum"), {key(Qt::Key_J)}, {}, {}, true},
      [this](bool on) { scene_view_->set_guides_visible(on); });
  guides->setChecked(true);

  const QString modes[] = {tr("Colour by &class"), tr("Colour by &intensity"), tr("Colour by &height"),
                           tr("Colour by &source scan (aggregated cloud)")};
  for (int m = 0; m < 4; ++m) {
    QAction* a = actions_->add({QString("view.coloring.%1").arg(m),
                                view,
                                modes[m],
                                {key(Qt::ALT | (Qt::Key_1 + m))},
                                {},
                                {},
                                true,
                                "coloring"},
                               [this, m] { set_coloring(static_cast<CloudColoring>(m)); });
    a->setChecked(m == 0);
  }
  actions_->separator(view);
  actions_->add({"view.compare",
                 view,
                 tr("&Compare side by side (truth, or a second labels folder)"),
                 {key(Qt::Key_C)},
                 {},
                 {},
                 true},
                [this](bool on) { set_compare(on); });
  actions_->add({"view.hide_unobserved",
                 view,
                 tr("Hide &unobserved voxels (neither the LiDAR nor the camera saw them: the scan's masks)"),
                 {key(Qt::SHIFT | Qt::Key_I)},
                 {},
                 {},
                 true},
                [this](bool on) { set_hide_unobserved(on); });
  actions_->add({"view.reset_camera", view, tr("&Reset camera"), {key(Qt::Key_R)}, {}, "zoom-fit-best"},
                [this] { scene_view_->reset_camera(); });
  actions_->add({"view.clip", view, tr("Clip to &box (see the Clipping box panel)"), {key(Qt::Key_B)}},
                [this] { clip_panel_->toggle(); });
}

void MainWindow::declare_pipeline_actions() {
  const QString pipeline = tr("&Pipeline");
  const auto can_start = [this] { return session_->has_scan() && !job_->running(); };
  actions_->add(
      {"pipeline.generate",
       pipeline,
       tr("&Generate ground truth for this scan's window"),
       {key(Qt::CTRL | Qt::Key_G)},
       tr("Runs wildocc generate for the window holding this scan, in the background; results are cached"),
       {},
       false,
       {},
       can_start},
      [this] { generate_current_window(); });
  actions_->add({"pipeline.offocc",
                 pipeline,
                 tr("Run &OFFOcc on this scan"),
                 {key(Qt::CTRL | Qt::SHIFT | Qt::Key_P)},
                 {},
                 {},
                 false,
                 {},
                 can_start},
                [this] { run_offocc(); });
  actions_->add({"pipeline.checkpoint", pipeline, tr("Choose OFFOcc c&heckpoint…")}, [this] {
    const QString folder =
        QFileDialog::getExistingDirectory(this, tr("OFFOcc checkpoint folder (wildocc train --out)"),
                                          QSettings().value("offocc/checkpoint").toString());
    if (!folder.isEmpty()) set_offocc_checkpoint(folder);
  });
  actions_->add({"pipeline.config", pipeline, tr("Choose pipeline &config…")}, [this] {
    const QString file = QFileDialog::getOpenFileName(
        this, tr("Ground-truth config (YAML, as resources/configs/generate.yaml)"),
        QSettings().value("pipeline/config").toString(), tr("YAML (*.yaml *.yml)"));
    if (!file.isEmpty()) QSettings().setValue("pipeline/config", file);
  });
}

// Every action with its menu and keys, in a window of its own that scrolls
// (seventy-odd rows do not fit a message box) and does not block the studio.
void MainWindow::show_shortcuts() {
  auto* dialog = new QDialog(this);
  dialog->setObjectName("shortcuts");
  dialog->setWindowTitle(tr("Shortcuts"));
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  auto* text = new QTextBrowser(dialog);
  text->setHtml(actions_->shortcut_table());
  auto* layout = new QVBoxLayout(dialog);
  layout->addWidget(text);
  dialog->resize(640, 640);
  dialog->show();
}

// Recent sequences change at run time: a submenu of File, outside the registry's fixed declarations.
void MainWindow::update_recent_menu() {
  QMenu* file = actions_->menu(tr("&File"));
  if (!file) return;
  QMenu* recent = file->findChild<QMenu*>("recent");
  if (!recent) {
    recent = new QMenu(tr("&Recent sequences"), file);
    recent->setObjectName("recent");
    file->insertMenu(actions_->find("file.save"), recent)->setObjectName("recent_menu");
    file->insertSeparator(actions_->find("file.save"));
  }
  recent->clear();
  const QStringList folders = recent_sequences();
  for (int r = 0; r < folders.size(); ++r) {
    QAction* a = recent->addAction(QString("&%1 %2").arg(r + 1).arg(folders[r]), this,
                                   [this, folder = folders[r]] { open_sequence(folder); });
    a->setShortcut(key(Qt::CTRL | Qt::ALT | (Qt::Key_1 + r)));
  }
  recent->setEnabled(!folders.isEmpty());
}

QString MainWindow::about_text() const {
  return tr("<b>WildOcc Studio</b> %1<br>git revision %2<br><br>Build, inspect and correct 3D semantic occupancy "
            "ground truth of off-road scenes (the WildOcc pipeline), and run OFFOcc against it.")
      .arg(WILDOCC_VERSION, WILDOCC_GIT_REVISION);
}

}  // namespace wildocc
