#pragma once
// Driving the real studio window in GUI tests: the mouse over the 3D view,
// answers to the modal boxes the studio asks, and reading a grid from disk.
#include <QApplication>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPushButton>
#include <QTest>
#include <QTimer>
#include <filesystem>
#include <vector>

#include "app/studio/main_window.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "widgets/views/scene_view.h"

namespace wildocc::test {

inline QWidget* vtk_widget(MainWindow& window) {
  return window.scene_view()->findChild<QWidget*>();
}

inline void move_to(QWidget* widget, const QPoint& p, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  QMouseEvent move(QEvent::MouseMove, p, widget->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, modifiers);
  QApplication::sendEvent(widget, &move);
}

// A left-button drag through the points, as a user's mouse would make it;
// returns every position the mouse went through.
inline std::vector<QPoint> drag(QWidget* widget, const std::vector<QPoint>& points,
                                Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  std::vector<QPoint> path{points.front()};
  QTest::mousePress(widget, Qt::LeftButton, modifiers, points.front());
  for (size_t n = 1; n < points.size(); ++n)
    for (int step = 1; step <= 4; ++step) {
      path.push_back(points[n - 1] + (points[n] - points[n - 1]) * step / 4);
      move_to(widget, path.back(), modifiers);
    }
  QTest::mouseRelease(widget, Qt::LeftButton, modifiers, points.back());
  return path;
}

// A widget position over a shown voxel of `label` (any class when 0); null when none.
inline QPoint pixel_on(MainWindow& window, uint8_t label = 0) {
  QWidget* w = vtk_widget(window);
  for (int y = w->height() / 3; y < w->height() - 10; y += 7)
    for (int x = 20; x < w->width() - 20; x += 7)
      if (const auto hit = window.scene_view()->pick({x, y}))
        if (label == 0 || window.shown_grid()->at(hit->voxel[0], hit->voxel[1], hit->voxel[2]) == label)
          return {x, y};
  return {};
}

// The paint brush (K) dragged 30 px over the labels; false when no voxel is on screen.
inline bool paint_a_stroke(MainWindow& window) {
  QTest::keyClick(&window, Qt::Key_K);
  const QPoint at = pixel_on(window);
  if (at.isNull()) return false;
  drag(vtk_widget(window), {at, at + QPoint(30, 0)});
  return true;
}

// Clicks `button` of the next modal message box the studio opens; counts the boxes answered.
class ModalAnswers {
 public:
  void next(QMessageBox::StandardButton button) {
    QTimer::singleShot(50, [this, button] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      ++asked;
      texts.push_back(box->text());
      box->button(button)->click();
    });
  }
  int asked = 0;
  QStringList texts;
};

// A fresh copy of the generated labels folder `generated` under `under`, for one test to edit.
inline QString copy_labels(const QString& generated, const QString& under, int& copies) {
  const std::filesystem::path to =
      std::filesystem::path(under.toStdString()) / ("labels" + std::to_string(copies++));
  std::filesystem::copy(generated.toStdString(), to, std::filesystem::copy_options::recursive);
  return QString::fromStdString(to.string());
}

// The window shown and active on the sequence and labels, as a user opens them.
inline void open_window(MainWindow& window, const QString& sequence, const QString& labels) {
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QApplication::setActiveWindow(&window);
  QVERIFY(!window.open_sequence(sequence, false));
  QVERIFY(!window.open_labels(labels, false));
  window.scene_view()->grab_frame();
}

inline OccupancyGrid grid_on_disk(const std::filesystem::path& file) {
  return read_occupancy(file, OccupancyFormat::WildOcc, GridSpec::paper_default(),
                        Ontology::default_ontology());
}

}  // namespace wildocc::test
