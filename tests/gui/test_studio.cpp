// The studio window: opens a synthetic sequence, steps through scans with the
// keyboard, and renders a non-uniform 3D view with the class colours.
#include <QtTest/QtTest>
#include <QListWidget>
#include <set>

#include "app/studio/main_window.h"
#include "widgets/views/opengl_setup.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/synth/synth_sequence.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;

class TestStudio : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_;

 private slots:
  void initTestCase() {
    synth::SynthConfig config = synth::SynthConfig::preset("plot");
    config.scans = 4;
    config.lidar.columns = 1024;
    config.image_width = 240;
    config.image_height = 150;
    SilentProgress quiet;
    synth::synthesize(tmp_.path().toStdString(), config, Ontology::default_ontology(), quiet);
    sequence_ = tmp_.path() + "/00000";
  }

  void opens_a_sequence_and_steps_through_its_scans() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Xvfb has no window manager to activate the window; Qt's shortcuts need
    // an active window.
    QApplication::setActiveWindow(&window);
    QVERIFY(!window.open_sequence(sequence_, false));
    QCOMPARE(window.scan_list()->count(), 4);
    QCOMPARE(window.current_scan(), 0);
    QTest::keyClick(&window, Qt::Key_Right);
    QCOMPARE(window.current_scan(), 1);
    QTest::keyClick(&window, Qt::Key_End);
    QCOMPARE(window.current_scan(), 3);
    QTest::keyClick(&window, Qt::Key_Left);
    QCOMPARE(window.current_scan(), 2);
    QVERIFY(window.scene_view()->point_count() > 10000);
  }

  void reports_a_bad_sequence_without_crashing() {
    MainWindow window;
    const auto error = window.open_sequence(tmp_.path() + "/no-such-sequence", false);
    QVERIFY(error);
    QVERIFY(error->contains("sequence folder does not exist"));
    QVERIFY(!window.sequence());
  }

  void renders_the_scan_in_class_colours() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    const QImage frame = window.scene_view()->grab_frame();
    QVERIFY(frame.width() > 100 && frame.height() > 100);
    std::set<QRgb> colours;
    for (int y = 0; y < frame.height(); y += 2)
      for (int x = 0; x < frame.width(); x += 2) colours.insert(frame.pixel(x, y));
    if (colours.size() < 4) {
      frame.save(QDir::tempPath() + "/test_studio_actual.png");
      QFAIL("the 3D view is (nearly) uniform; saved test_studio_actual.png in the temp folder");
    }
    // Grass (0,102,0) is the most common class of the synthetic world.
    bool grass = false;
    const Rgb g = Ontology::default_ontology().find_raw(3)->color;
    for (QRgb c : colours) grass |= qRed(c) == g[0] && qGreen(c) == g[1] && qBlue(c) == g[2];
    QVERIFY(grass);
  }
};

int main(int argc, char** argv) {
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  TestStudio test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_studio.moc"
