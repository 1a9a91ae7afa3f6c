// wildocc-render draws with no X server at all (DISPLAY removed from its
// environment) through each of its OpenGL contexts, Mesa's EGL and OSMesa:
// both renders match the reference the studio's 3D view is held to under X
// (test_screenshots' scene-truth-voxels: the same scan, grid, size and
// camera), under the same tolerance (tests/gui/screenshot_compare.h).
#include <QtTest/QtTest>

#include "tests/gui/screenshot_compare.h"
#include "tests/support/test_support.h"

using namespace wildocc;

class TestRenderNoX : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

  struct Run {
    int exit_code = -1;
    QString output;
    QImage image;
  };

  // extra_env: NAME=VALUE pairs added to the (display-less) environment.
  Run render(const QStringList& gl, const QStringList& extra_env = {}) {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    env.remove("WAYLAND_DISPLAY");
    for (const QString& pair : extra_env) env.insert(pair.section('=', 0, 0), pair.section('=', 1));
    p.setProcessEnvironment(env);
    p.setProcessChannelMode(QProcess::MergedChannels);
    const QString out = tmp_.path() + "/render-" + gl.join("-") + ".png";
    QFile::remove(out);
    p.start(WILDOCC_RENDER, QStringList{tmp_.path() + "/00000", "--scan", "2", "--layer", "truth",
                                        "--no-points", "--size", "640x400", "--out", out} +
                                gl);
    Run run;
    if (!p.waitForFinished(-1)) return run;
    run.exit_code = p.exitCode();
    run.output = QString::fromUtf8(p.readAll());
    run.image = QImage(out).convertToFormat(QImage::Format_RGB888);
    return run;
  }

  void check_matches_reference(const QString& gl) {
    const Run run = render({"--gl", gl});
    QVERIFY2(run.exit_code == 0, qPrintable(run.output));
    QVERIFY2(!run.output.contains("ERR|"), qPrintable(run.output));
    QVERIFY2(run.output.contains("through " + gl), qPrintable(run.output));
    test::compare_with_reference(run.image, "scene-truth-voxels");
  }

 private slots:
  void initTestCase() { test::synthesize_plot(tmp_.path().toStdString(), 3); }

  void egl_render_matches_the_reference() { check_matches_reference("egl"); }
  void osmesa_render_matches_the_reference() { check_matches_reference("osmesa"); }

  void the_default_is_the_first_context_that_starts() {
    const Run run = render({});
    QVERIFY2(run.exit_code == 0, qPrintable(run.output));
    QVERIFY2(run.output.contains("through egl"), qPrintable(run.output));
  }

  // GLVND with no EGL vendor library: EGL cannot start, OSMesa draws.
  void without_egl_the_default_falls_back_to_osmesa() {
    const QStringList no_egl{"__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json"};
    const Run fallback = render({}, no_egl);
    QVERIFY2(fallback.exit_code == 0, qPrintable(fallback.output));
    QVERIFY2(fallback.output.contains("through osmesa"), qPrintable(fallback.output));
    test::compare_with_reference(fallback.image, "scene-truth-voxels");
    const Run egl_only = render({"--gl", "egl"}, no_egl);
    QVERIFY(egl_only.exit_code != 0);
    QVERIFY2(egl_only.output.contains("error: EGL:"), qPrintable(egl_only.output));
  }

  void both_contexts_draw_the_same_pixels() {
    const QImage egl = render({"--gl", "egl"}).image, osmesa = render({"--gl", "osmesa"}).image;
    QVERIFY(!egl.isNull() && egl.size() == osmesa.size());
    QCOMPARE(test::bad_pixel_fraction(egl, osmesa), 0.0);
  }

  void an_unknown_context_is_refused() {
    const Run run = render({"--gl", "vulkan"});
    QVERIFY(run.exit_code != 0);
    QVERIFY2(run.output.contains("--gl"), qPrintable(run.output));
    QVERIFY(run.image.isNull());
  }
};

QTEST_GUILESS_MAIN(TestRenderNoX)
#include "test_render_nox.moc"
