// wildocc-render draws with no X server at all: DISPLAY is removed from its
// environment, and it must still write a non-uniform render in class colours.
#include <QtTest/QtTest>
#include <set>

#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/synth/synth_sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;

class TestRenderNoX : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private slots:
  void renders_without_a_display() {
    test::synthesize_plot(tmp_.path().toStdString(), 2);
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    env.remove("WAYLAND_DISPLAY");
    p.setProcessEnvironment(env);
    p.setProcessChannelMode(QProcess::MergedChannels);
    const QString out = tmp_.path() + "/render.png";
    p.start(WILDOCC_RENDER, {tmp_.path() + "/00000", "--scan", "1", "--layer", "truth", "--size", "640x400", "--out", out});
    QVERIFY(p.waitForFinished(-1));
    const QString output = QString::fromUtf8(p.readAll());
    QVERIFY2(p.exitCode() == 0, qPrintable(output));
    QVERIFY2(!output.contains("ERR|"), qPrintable(output));
    const QImage image(out);
    QCOMPARE(image.size(), QSize(640, 400));
    std::set<QRgb> colours;
    for (int y = 0; y < image.height(); y += 2)
      for (int x = 0; x < image.width(); x += 2) colours.insert(image.pixel(x, y));
    QVERIFY2(colours.size() > 20, "the render is (nearly) uniform");
  }
};

QTEST_GUILESS_MAIN(TestRenderNoX)
#include "test_render_nox.moc"
