// "Edit what you see", through the real studio window: every tool (brushes,
// selections, fills, add voxel, the clipping box's relabel / clear, accepting
// OFFOcc's prediction) under every visibility rule (a hidden class, the
// z-slice, the clipping box, a class lock) leaves the voxels the rule hides or
// locks as they were and still changes shown ones; the eyedropper (I, and
// Alt+click in any tool); the accept-prediction brush's voxels and their
// provenance on disk.
#include <QtTest/QtTest>

#include <QAction>
#include <QSettings>
#include <QStandardPaths>
#include <QTreeWidget>
#include <QUndoStack>
#include <algorithm>
#include <functional>
#include <set>

#include "app/studio/actions/action_registry.h"
#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "core/common/progress.h"
#include "core/editing/edited_labels.h"
#include "core/editing/voxel_selection.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
const GridSpec kSpec = GridSpec::paper_default();

uint8_t class_id(const char* name) { return Ontology::default_ontology().find_occupancy(name)->id; }

bool occupied(uint8_t label) { return label != kEmpty && label != kIgnore; }

std::set<uint32_t> differing(const OccupancyGrid& a, const OccupancyGrid& b) {
  std::set<uint32_t> out;
  for (size_t v = 0; v < a.size(); ++v)
    if (a.labels()[v] != b.labels()[v]) out.insert(static_cast<uint32_t>(v));
  return out;
}

QWidget* view_widget(MainWindow& window) { return window.scene_view()->findChild<QWidget*>(); }

QTreeWidgetItem* legend_row(MainWindow& window, uint8_t cls) {
  for (int r = 0; r < window.legend()->topLevelItemCount(); ++r)
    if (window.legend()->topLevelItem(r)->data(0, Qt::UserRole).toInt() == cls) return window.legend()->topLevelItem(r);
  return nullptr;
}

// A left-button drag through `points` in small mouse moves, as a hand makes it.
void drag_through(QWidget* widget, const std::vector<QPoint>& points, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  QTest::mousePress(widget, Qt::LeftButton, modifiers, points.front());
  for (size_t n = 1; n < points.size(); ++n)
    for (int step = 1; step <= 5; ++step) {
      const QPoint p = points[n - 1] + (points[n] - points[n - 1]) * step / 5;
      QMouseEvent move(QEvent::MouseMove, p, widget->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, modifiers);
      QApplication::sendEvent(widget, &move);
    }
  QTest::mouseRelease(widget, Qt::LeftButton, modifiers, points.back());
}

enum class Rule { HiddenClass, ZSlice, ClipBox, Lock };
enum class Act {
  Paint, Erase, Rectangle, Lasso, FloodFill, ColumnFill, ColumnClear, AddVoxel,
  BoxRelabel, BoxClear, AcceptBrush, AcceptBox
};
constexpr double kRadius = 3;  // brush radius, voxels
}  // namespace

class TestEditVisibility : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, generated_;
  int copies_ = 0;
  std::unique_ptr<MainWindow> window_;  // shared by the rule × tool rows; each row undoes its edit
  OccupancyGrid original_, prediction_;
  uint8_t guarded_ = 0;  // the class the hidden-class and lock rules act on
  uint8_t paint_ = 0;    // the class painted with
  int k_max_ = 0;
  std::pair<VoxelIndex, VoxelIndex> box_;

  QString fresh_labels() {
    const fs::path to = fs::path(tmp_.path().toStdString()) / ("labels" + std::to_string(copies_++));
    fs::copy(generated_.toStdString(), to, fs::copy_options::recursive);
    return QString::fromStdString(to.string());
  }

  void open(MainWindow& window, const QString& labels) {
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QApplication::setActiveWindow(&window);
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels, false));
    window.scene_view()->grab_frame();
  }

  // OFFOcc's stand-in: the labels with every other occupied voxel relabelled,
  // every fourth removed, and a voxel added on top of some columns.
  static OccupancyGrid make_prediction(const OccupancyGrid& labels, uint8_t relabel) {
    OccupancyGrid out = labels;
    for (size_t v = 0; v < labels.size(); ++v) {
      const uint8_t l = labels.labels()[v];
      if (!occupied(l)) continue;
      if (v % 4 == 1) out.labels()[v] = kEmpty;
      else if (v % 2 == 0) out.labels()[v] = l == relabel ? class_id("bush") : relabel;
      const VoxelIndex i = kSpec.unravel(v);
      if (v % 3 == 0 && i[2] + 1 < kSpec.dims[2] && labels.at(i[0], i[1], i[2] + 1) == kEmpty) out.set(i[0], i[1], i[2] + 1, relabel);
    }
    return out;
  }

  // What MainWindow is to do (set_prediction_source over its predictions):
  // here the test's own prediction of scan 0.
  static void wire_prediction(MainWindow& window, const OccupancyGrid& prediction) {
    window.edit_tools().set_prediction_source(
        [&window, &prediction]() -> const OccupancyGrid* { return window.current_scan() == 0 ? &prediction : nullptr; });
  }

  bool protects(Rule rule, uint32_t v) const {
    const VoxelIndex i = kSpec.unravel(v);
    switch (rule) {
      case Rule::HiddenClass:
      case Rule::Lock: return original_.labels()[v] == guarded_;
      case Rule::ZSlice: return i[2] > k_max_;
      case Rule::ClipBox:
        for (size_t a = 0; a < 3; ++a)
          if (i[a] < box_.first[a] || i[a] > box_.second[a]) return true;
        return false;
    }
    return false;
  }

  void set_rule(Rule rule, bool on) {
    MainWindow& w = *window_;
    switch (rule) {
      case Rule::HiddenClass: legend_row(w, guarded_)->setCheckState(0, on ? Qt::Unchecked : Qt::Checked); break;
      case Rule::Lock: legend_row(w, guarded_)->setCheckState(2, on ? Qt::Checked : Qt::Unchecked); break;
      case Rule::ZSlice: w.set_z_slice(on ? k_max_ : -1); break;
      case Rule::ClipBox:
        w.set_clip_box(on ? std::optional(box_) : std::nullopt);
        break;
    }
    w.scene_view()->grab_frame();
  }

  // Would the act change voxel v (of the labels) if it ignored the rule?
  bool act_would_change(Act act, uint32_t v) const {
    const uint8_t l = original_.labels()[v];
    switch (act) {
      case Act::Paint:
      case Act::ColumnFill: return l != paint_ && (occupied(l) || act == Act::ColumnFill);
      case Act::AcceptBrush: return prediction_.labels()[v] != l;
      default: return occupied(l);
    }
  }

  // A widget position for a pointer act, over a shown voxel from which the act
  // would reach a voxel the rule protects (if it ignored the rule); any shown
  // voxel where no act can reach one (a flood fill stays in its class, a
  // selection of shown voxels only).
  QPoint aim(Act act, Rule rule, bool& reaches) {
    MainWindow& w = *window_;
    QWidget* widget = view_widget(w);
    const OccupancyGrid& grid = w.editor().grid(0);
    QPoint any;
    reaches = false;
    for (int y = widget->height() / 4; y < widget->height() - 20; y += 6)
      for (int x = 30; x < widget->width() - 30; x += 6) {
        const auto hit = w.scene_view()->pick({x, y});
        if (!hit) continue;
        const VoxelIndex h = hit->voxel;
        const uint8_t l = grid.at(h[0], h[1], h[2]);
        if (l == paint_) continue;  // painting it would change nothing
        if (rule == Rule::Lock && l == guarded_) continue;  // a locked voxel under the cursor: nothing to change
        if (any.isNull()) any = {x, y};
        if (reaches_protected(act, rule, h, {x, y})) {
          reaches = true;
          return {x, y};
        }
      }
    return any;
  }

  bool reaches_protected(Act act, Rule rule, const VoxelIndex& h, const QPoint& at) {
    const auto guarded = [&](uint32_t v) { return protects(rule, v) && act_would_change(act, v); };
    switch (act) {
      case Act::Paint:
      case Act::Erase:
      case Act::AcceptBrush:
        for (uint32_t v : select_sphere(kSpec, kSpec.center(h[0], h[1], h[2]), kRadius))
          if (guarded(v)) return true;
        return false;
      case Act::ColumnFill:
      case Act::ColumnClear:
        for (uint32_t v : select_column(original_, kSpec, h[0], h[1], act == Act::ColumnClear))
          if (guarded(v)) return true;
        return false;
      case Act::FloodFill:
        for (uint32_t v : flood_fill(original_, kSpec, h))
          if (guarded(v)) return true;
        return false;
      case Act::AddVoxel: {
        // The voxel in front of the hit face lies where the rule hides space.
        const auto [origin, direction] = window_->scene_view()->ray_at(at);
        const auto before = voxel_before_hit(original_, kSpec, window_->scene_view()->voxel_filter(), origin, direction);
        return before && protects(rule, static_cast<uint32_t>(kSpec.linear_index((*before)[0], (*before)[1], (*before)[2])));
      }
      default:  // rectangle and lasso: a protected voxel shows right beside the cursor, inside the selection
        for (int dx : {-10, 0, 10})
          for (int dy : {-10, 0, 10})
            if (const auto near = window_->scene_view()->pick(at + QPoint(dx, dy)))
              if (guarded(static_cast<uint32_t>(kSpec.linear_index(near->voxel[0], near->voxel[1], near->voxel[2])))) return true;
        return false;
    }
  }

  // Performs the act once at `at` (pointer acts) or over the whole grid (box acts).
  void perform(Act act, Rule rule, const QPoint& at) {
    MainWindow& w = *window_;
    EditTools& tools = w.edit_tools();
    QWidget* widget = view_widget(w);
    const VoxelIndex all_lo{0, 0, 0}, all_hi{kSpec.dims[0] - 1, kSpec.dims[1] - 1, kSpec.dims[2] - 1};
    tools.set_label(paint_);
    tools.set_radius(kRadius);
    tools.set_front_only(false);
    switch (act) {
      case Act::Paint: tools.set_tool(EditTool::Paint); break;
      case Act::Erase: tools.set_tool(EditTool::Erase); break;
      case Act::AcceptBrush: tools.set_tool(EditTool::AcceptPrediction); break;
      case Act::Rectangle: tools.set_tool(EditTool::Rectangle); break;
      case Act::Lasso: tools.set_tool(EditTool::Lasso); break;
      case Act::FloodFill: tools.set_tool(EditTool::FloodFill); break;
      case Act::ColumnFill: tools.set_tool(EditTool::ColumnFill); break;
      case Act::ColumnClear: tools.set_tool(EditTool::ColumnClear); break;
      case Act::AddVoxel: tools.set_tool(EditTool::AddVoxel); break;
      case Act::BoxRelabel:
      case Act::BoxClear: {
        // The box edits act on the clipping box panel's box: the whole grid, unless the rule is the box.
        if (rule != Rule::ClipBox) w.set_clip_box(std::pair{all_lo, all_hi});
        QVERIFY(w.edit_box(act == Act::BoxClear));
        if (rule != Rule::ClipBox) w.set_clip_box(std::nullopt);
        return;
      }
      case Act::AcceptBox: QVERIFY(tools.accept_prediction_in_box(all_lo, all_hi)); return;
    }
    if (act == Act::Paint || act == Act::Erase || act == Act::AcceptBrush) {
      drag_through(widget, {at, at + QPoint(8, 0)});
    } else if (act == Act::Rectangle) {
      drag_through(widget, {at - QPoint(30, 30), at + QPoint(30, 30)});
    } else if (act == Act::Lasso) {
      drag_through(widget, {at + QPoint(-35, 0), at + QPoint(0, -35), at + QPoint(35, 0), at + QPoint(0, 35), at + QPoint(-35, 0)});
    } else {
      QTest::mouseClick(widget, Qt::LeftButton, Qt::NoModifier, at);
    }
    tools.set_tool(EditTool::Navigate);
  }

  // Add voxel: aimed at a face whose front voxel is space the rule hides,
  // nothing is added; at a face whose front voxel is shown empty space, it is.
  void check_add_voxel(Rule rule, const QPoint& hidden_front, bool aimed) {
    if (aimed) {
      perform(Act::AddVoxel, rule, hidden_front);
      QVERIFY2(window_->editor().grid(0) == original_, "a voxel was added where the rule hides space");
    }
    QPoint at;
    QWidget* widget = view_widget(*window_);
    for (int y = widget->height() / 4; y < widget->height() - 20 && at.isNull(); y += 6)
      for (int x = 30; x < widget->width() - 30 && at.isNull(); x += 6) {
        const auto [origin, direction] = window_->scene_view()->ray_at({x, y});
        const auto front = voxel_before_hit(original_, kSpec, window_->scene_view()->voxel_filter(), origin, direction);
        if (!front) continue;
        const auto v = static_cast<uint32_t>(kSpec.linear_index((*front)[0], (*front)[1], (*front)[2]));
        if (original_.labels()[v] == kEmpty && !protects(rule, v)) at = {x, y};
      }
    QVERIFY(!at.isNull());
    perform(Act::AddVoxel, rule, at);
    const auto added = differing(original_, window_->editor().grid(0));
    QCOMPARE(added.size(), size_t(1));
    QVERIFY(!protects(rule, *added.begin()));
    undo_all();
  }

  void undo_all() {
    while (window_->editor().undo_stack()->canUndo()) window_->editor().undo_stack()->undo();
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QSettings().clear();
    sequence_ = QString::fromStdString(test::synthesize_plot(tmp_.path().toStdString(), 4, 240, 150).string());
    SilentProgress quiet;
    GtConfig gt = GtConfig::paper_depths();
    gt.depth_ground = 7;
    gt.depth_non_ground = 8;
    generated_ = tmp_.path() + "/generated";
    generate_ground_truth(Sequence::open(sequence_.toStdString()), generated_.toStdString(), gt, quiet);

    window_ = std::make_unique<MainWindow>();
    open(*window_, fresh_labels());
    original_ = window_->editor().grid(0);
    // The rules' parameters from the scan itself: the most common class (the
    // ground), a layer with voxels above and below, a box holding half the voxels' x range.
    std::array<size_t, 256> count{};
    std::vector<int> ks, is;
    for (size_t v = 0; v < original_.size(); ++v)
      if (const uint8_t l = original_.labels()[v]; occupied(l)) {
        ++count[l];
        ks.push_back(kSpec.unravel(v)[2]);
        is.push_back(kSpec.unravel(v)[0]);
      }
    QVERIFY(ks.size() > 1000);
    guarded_ = static_cast<uint8_t>(std::max_element(count.begin() + 1, count.begin() + 255) - count.begin());
    paint_ = class_id("rubble") == guarded_ ? class_id("barrier") : class_id("rubble");
    std::sort(ks.begin(), ks.end());
    std::sort(is.begin(), is.end());
    k_max_ = ks[ks.size() * 3 / 5];
    // The near half is clipped, so that the box's cut faces the camera (behind,
    // looking ahead); so are the highest layers, which columns reach.
    box_ = {{is[is.size() / 2], 0, 0}, {kSpec.dims[0] - 1, kSpec.dims[1] - 1, ks[ks.size() * 4 / 5]}};
    qInfo("guarded class %d (%zu voxels), paint %d, z-slice k <= %d, box i >= %d, k <= %d", guarded_, count[guarded_],
          paint_, k_max_, box_.first[0], box_.second[2]);
    prediction_ = make_prediction(original_, class_id("mud"));
    window_->set_prediction(0, prediction_);
    wire_prediction(*window_, prediction_);
    window_->set_voxel_source(VoxelSource::Labels);  // set_prediction shows the prediction's layer
    window_->scene_view()->grab_frame();
    QVERIFY(window_->edit_tools().tool_actions().size() >= 11);
  }

  void cleanup() {
    if (!window_) return;
    window_->edit_tools().set_tool(EditTool::Navigate);
    undo_all();
    for (Rule r : {Rule::HiddenClass, Rule::ZSlice, Rule::ClipBox, Rule::Lock}) set_rule(r, false);
  }

  void a_tool_leaves_what_the_rule_protects_data() {
    QTest::addColumn<int>("act");
    QTest::addColumn<int>("rule");
    const std::pair<Act, const char*> acts[] = {
        {Act::Paint, "paint"},          {Act::Erase, "erase"},          {Act::Rectangle, "rectangle"},
        {Act::Lasso, "lasso"},          {Act::FloodFill, "flood fill"}, {Act::ColumnFill, "column fill"},
        {Act::ColumnClear, "column clear"}, {Act::AddVoxel, "add voxel"}, {Act::BoxRelabel, "box relabel"},
        {Act::BoxClear, "box clear"},   {Act::AcceptBrush, "accept-prediction brush"},
        {Act::AcceptBox, "accept prediction in box"}};
    const std::pair<Rule, const char*> rules[] = {
        {Rule::HiddenClass, "hidden class"}, {Rule::ZSlice, "z-slice"}, {Rule::ClipBox, "clip box"}, {Rule::Lock, "lock"}};
    for (const auto& [act, act_name] : acts)
      for (const auto& [rule, rule_name] : rules)
        QTest::newRow(qPrintable(QString("%1 / %2").arg(act_name, rule_name))) << static_cast<int>(act) << static_cast<int>(rule);
  }

  // The rule's voxels are unchanged after the act, and the act changed shown
  // voxels; where the act can reach a protected voxel at all, it is aimed so
  // that it would (the test cannot pass by the act missing them). One undo step, undone.
  void a_tool_leaves_what_the_rule_protects() {
    QFETCH(int, act);
    QFETCH(int, rule);
    const auto a = static_cast<Act>(act);
    const auto r = static_cast<Rule>(rule);
    QVERIFY(window_->editor().grid(0) == original_);
    set_rule(r, true);
    QPoint at;
    const bool pointer = a != Act::BoxRelabel && a != Act::BoxClear && a != Act::AcceptBox;
    // A flood fill stays in its class (hidden / locked: never another's voxels);
    // a hidden class or a lock never lies in front of a face for add voxel; the
    // selections take shown voxels only, so only a lock is theirs to keep.
    const bool can_reach = !(a == Act::FloodFill && (r == Rule::HiddenClass || r == Rule::Lock)) &&
                           !(a == Act::AddVoxel && (r == Rule::HiddenClass || r == Rule::Lock)) &&
                           !((a == Act::Rectangle || a == Act::Lasso) && r != Rule::Lock);
    if (pointer) {
      bool reaches = false;
      at = aim(a, r, reaches);
      QVERIFY2(!at.isNull(), "no shown voxel on screen");
      if (can_reach) QVERIFY2(reaches, "no position where the tool reaches a voxel the rule protects");
    }
    if (a == Act::AddVoxel) {
      check_add_voxel(r, at, can_reach);
      return;
    }
    perform(a, r, at);
    const OccupancyGrid& after = window_->editor().grid(0);
    const auto changed = differing(original_, after);
    size_t bad = 0;
    for (uint32_t v : changed) bad += protects(r, v);
    QVERIFY2(bad == 0, qPrintable(QString("%1 of %2 changed voxels are protected by the rule").arg(bad).arg(changed.size())));
    QVERIFY2(!changed.empty(), "the tool changed no shown voxel");
    if (a == Act::AcceptBrush || a == Act::AcceptBox) {
      const auto& provenance = window_->editor().provenance(0);
      for (uint32_t v : changed) {
        QCOMPARE(after.labels()[v], prediction_.labels()[v]);
        QCOMPARE(provenance[v], uint8_t(kAcceptedPrediction));
      }
    }
    undo_all();
    QVERIFY(window_->editor().grid(0) == original_);
  }

  // I picks the class of the first shown voxel under the cursor; Alt+click does
  // it in any tool (here the paint brush, which must not paint), and a hidden class is looked through.
  void the_eyedropper_picks_the_class_under_the_cursor() {
    MainWindow& w = *window_;
    QWidget* widget = view_widget(w);
    QSignalSpy said(&w.edit_tools(), &EditTools::message);
    const auto find = [&](std::function<bool(uint8_t)> wanted) {
      for (int y = widget->height() / 4; y < widget->height() - 20; y += 6)
        for (int x = 30; x < widget->width() - 30; x += 6)
          if (const auto hit = w.scene_view()->pick({x, y}))
            if (wanted(original_.at(hit->voxel[0], hit->voxel[1], hit->voxel[2]))) return QPoint(x, y);
      return QPoint();
    };
    const uint8_t other = guarded_ == class_id("tree") ? class_id("bush") : class_id("tree");
    w.edit_tools().set_label(other);
    QTest::keyClick(&w, Qt::Key_I);
    QCOMPARE(w.edit_tools().tool(), EditTool::Eyedropper);
    QPoint at = find([&](uint8_t l) { return l == guarded_; });
    QVERIFY(!at.isNull());
    QTest::mouseClick(widget, Qt::LeftButton, Qt::NoModifier, at);
    QCOMPARE(w.edit_tools().label(), guarded_);
    const QString name = QString::fromStdString(Ontology::default_ontology().find_occupancy(guarded_)->name);
    QVERIFY(!said.isEmpty() && said.back().front().toString().contains(name));

    QTest::keyClick(&w, Qt::Key_K);
    QCOMPARE(w.edit_tools().tool(), EditTool::Paint);
    at = find([&](uint8_t l) { return l != guarded_; });
    QVERIFY(!at.isNull());
    const auto hit = w.scene_view()->pick(at);
    const uint8_t under = original_.at(hit->voxel[0], hit->voxel[1], hit->voxel[2]);
    QTest::mouseClick(widget, Qt::LeftButton, Qt::AltModifier, at);
    QCOMPARE(w.edit_tools().label(), under);
    QVERIFY(w.editor().grid(0) == original_);  // Alt+click picks, it does not paint
    QCOMPARE(w.edit_tools().tool(), EditTool::Paint);

    // With the guarded class hidden, the ray passes through it to a shown voxel.
    at = find([&](uint8_t l) { return l == guarded_; });
    set_rule(Rule::HiddenClass, true);
    w.edit_tools().set_label(guarded_);
    const auto through = w.scene_view()->pick(at);
    QTest::mouseClick(widget, Qt::LeftButton, Qt::AltModifier, at);
    if (through) QCOMPARE(w.edit_tools().label(), original_.at(through->voxel[0], through->voxel[1], through->voxel[2]));
    else QCOMPARE(w.edit_tools().label(), guarded_);  // nothing shown there: the class stays
    QVERIFY(w.edit_tools().label() != guarded_ || !through);
  }

  // Shift+K drags set the brushed voxels to the prediction (occupied or
  // empty) with provenance "accepted prediction", in memory and, after Ctrl+S,
  // in the _provenance.npz; without a prediction the brush says so and does nothing.
  void the_accept_prediction_brush_takes_the_prediction_and_records_it() {
    const QString labels = fresh_labels();
    MainWindow window;
    open(window, labels);
    const OccupancyGrid original = window.editor().grid(0);
    QWidget* widget = view_widget(window);
    QPoint at;
    for (int y = widget->height() / 3; y < widget->height() - 20 && at.isNull(); y += 7)
      for (int x = 40; x < widget->width() - 60 && at.isNull(); x += 7)
        if (window.scene_view()->pick({x, y})) at = {x, y};
    QVERIFY(!at.isNull());

    QSignalSpy said(&window.edit_tools(), &EditTools::message);
    window.edit_tools().set_radius(4);
    QTest::keyClick(&window, Qt::Key_K, Qt::ShiftModifier);
    QCOMPARE(window.edit_tools().tool(), EditTool::AcceptPrediction);
    drag_through(widget, {at, at + QPoint(40, 0)});
    QVERIFY(window.editor().grid(0) == original);
    QVERIFY(!said.isEmpty() && said.back().front().toString().contains("no OFFOcc prediction"));

    const OccupancyGrid prediction = make_prediction(original, class_id("mud"));
    window.set_prediction(0, prediction);
    wire_prediction(window, prediction);
    window.set_voxel_source(VoxelSource::Labels);
    window.scene_view()->grab_frame();
    QTest::keyClick(&window, Qt::Key_K, Qt::ShiftModifier);
    drag_through(widget, {at, at + QPoint(40, 0)});
    const OccupancyGrid accepted = window.editor().grid(0);
    const auto changed = differing(original, accepted);
    QVERIFY2(changed.size() > 10, qPrintable(QString::number(changed.size())));
    size_t removed = 0, relabelled = 0;
    for (uint32_t v : changed) {
      QCOMPARE(accepted.labels()[v], prediction.labels()[v]);
      removed += accepted.labels()[v] == kEmpty;
      relabelled += occupied(original.labels()[v]) && occupied(accepted.labels()[v]);
    }
    QVERIFY(removed > 0 && relabelled > 0);
    QCOMPARE(window.editor().undo_stack()->count(), 1);
    const auto& provenance = window.editor().provenance(0);
    for (size_t v = 0; v < provenance.size(); ++v)
      QCOMPARE(provenance[v], uint8_t(changed.count(static_cast<uint32_t>(v)) ? kAcceptedPrediction : kFromVote));

    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == original);
    QVERIFY(std::all_of(window.editor().provenance(0).begin(), window.editor().provenance(0).end(),
                        [](uint8_t p) { return p == kFromVote; }));
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QTest::keyClick(&window, Qt::Key_S, Qt::ControlModifier);
    QVERIFY(!window.isWindowModified());
    const uint32_t frame = window.sequence()->frame(0);
    QVERIFY(fs::exists(provenance_path(labels.toStdString(), frame)));
    const auto on_disk = read_provenance(labels.toStdString(), frame, accepted.size());
    for (size_t v = 0; v < on_disk.size(); ++v)
      QCOMPARE(on_disk[v], uint8_t(changed.count(static_cast<uint32_t>(v)) ? kAcceptedPrediction : kFromVote));
  }

  // Edit › Pre-label from prediction (issue 39, item 7), with a prediction
  // that fills every voxel: only empty voxels outside mask_lidar that nobody
  // edited by hand take it, as one undo step, "accepted prediction"; the
  // test counts the observed and hand-edited voxels it changed: none.
  void pre_labels_change_no_observed_or_hand_edited_voxel() {
    const QString labels = fresh_labels();
    MainWindow window;
    open(window, labels);
    QWidget* widget = view_widget(window);
    QTest::keyClick(&window, Qt::Key_E);  // erase by hand first: empty voxels with provenance "manual edit"
    window.edit_tools().set_radius(4);
    QPoint at;
    for (int y = widget->height() / 3; y < widget->height() - 20 && at.isNull(); y += 7)
      for (int x = 40; x < widget->width() - 60 && at.isNull(); x += 7)
        if (window.scene_view()->pick({x, y})) at = {x, y};
    QVERIFY(!at.isNull());
    drag_through(widget, {at, at + QPoint(40, 0)});
    QTest::keyClick(&window, Qt::Key_Escape);
    const OccupancyGrid before = window.editor().grid(0);
    const std::vector<uint8_t> provenance = window.editor().provenance(0);
    QVERIFY(std::count(provenance.begin(), provenance.end(), uint8_t(kManualEdit)) > 0);
    const OccupancyGrid on_disk = read_occupancy(edited_path(labels.toStdString(), window.sequence()->frame(0)),
                                                 OccupancyFormat::WildOcc, kSpec, Ontology::default_ontology());
    const std::vector<uint8_t>* observed = on_disk.mask("mask_lidar");
    QVERIFY(observed);

    OccupancyGrid everything(before.dims());
    std::fill(everything.labels().begin(), everything.labels().end(), class_id("mud"));
    window.set_prediction(0, everything);
    window.set_voxel_source(VoxelSource::Labels);
    window.actions().find("edit.prelabel")->trigger();
    const OccupancyGrid after = window.editor().grid(0);
    size_t filled = 0, observed_changed = 0, hand_changed = 0, missed = 0;
    for (size_t v = 0; v < after.size(); ++v) {
      const bool changed = after.labels()[v] != before.labels()[v];
      observed_changed += changed && (*observed)[v];
      hand_changed += changed && provenance[v] == kManualEdit;
      const bool fillable = before.labels()[v] == kEmpty && !(*observed)[v] && provenance[v] != kManualEdit;
      missed += fillable != changed;
      filled += changed;
      if (changed) QCOMPARE(window.editor().provenance(0)[v], uint8_t(kAcceptedPrediction));
    }
    qInfo("pre-label: %zu voxels filled; observed changed %zu, hand-edited changed %zu", filled, observed_changed,
          hand_changed);
    QVERIFY(filled > 1000);
    QCOMPARE(observed_changed, size_t(0));
    QCOMPARE(hand_changed, size_t(0));
    QCOMPARE(missed, size_t(0));
    QVERIFY2(window.status_text().contains(QString("%1 voxels filled").arg(filled)), qPrintable(window.status_text()));
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);  // one undo step
    QVERIFY(window.editor().grid(0) == before);
  }
};

QTEST_MAIN(TestEditVisibility)
#include "test_edit_visibility.moc"
