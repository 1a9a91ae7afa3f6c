// Offscreen renders of the 3D view compared with reference images under a
// stated tolerance: a pixel is bad when a channel differs by more than 24,
// and at most 1 % of the pixels may be bad. The render must not be uniform
// (a GL context without X renders flat grey). On failure the actual image is
// saved beside the test binary. WILDOCC_UPDATE_REFERENCES=1 rewrites them.
#include <QtTest/QtTest>

#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "core/synth/synth_sequence.h"
#include "widgets/views/opengl_setup.h"
#include "tests/support/test_support.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;

namespace {
constexpr int kTolerance = 24;
constexpr double kBadPixelBudget = 0.01;

bool is_uniform(const QImage& image) {
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3)
      if (image.pixel(x, y) != image.pixel(0, 0)) return false;
  return true;
}

double bad_pixel_fraction(const QImage& a, const QImage& b) {
  size_t bad = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      if (std::abs(qRed(p) - qRed(q)) > kTolerance || std::abs(qGreen(p) - qGreen(q)) > kTolerance ||
          std::abs(qBlue(p) - qBlue(q)) > kTolerance)
        ++bad;
    }
  return double(bad) / (double(a.width()) * a.height());
}
}  // namespace

class TestScreenshots : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  std::optional<Sequence> sequence_;

  void compare_with_reference(const QImage& actual, const QString& name) {
    QVERIFY2(!is_uniform(actual), "the render is uniform: no working OpenGL context?");
    const QString reference = QStringLiteral(WILDOCC_REFERENCE_DIR "/") + name + ".png";
    if (qEnvironmentVariableIsSet("WILDOCC_UPDATE_REFERENCES")) {
      QVERIFY(actual.save(reference));
      QSKIP("reference rewritten");
    }
    const QImage expected = QImage(reference).convertToFormat(QImage::Format_RGB888);
    const QString saved = QCoreApplication::applicationDirPath() + "/" + name + "-actual.png";
    if (expected.isNull() || expected.size() != actual.size()) {
      actual.save(saved);
      QFAIL(qPrintable("missing or differently sized reference " + reference + "; actual saved to " + saved));
    }
    const double bad = bad_pixel_fraction(actual, expected);
    qInfo("%s: %.3f %% of pixels differ by more than %d", qPrintable(name), 100 * bad, kTolerance);
    if (bad > kBadPixelBudget) {
      actual.save(saved);
      QFAIL(qPrintable(QString("%1 %% bad pixels (budget %2 %%); actual saved to %3").arg(100 * bad).arg(100 * kBadPixelBudget).arg(saved)));
    }
  }

  QImage render(bool points, bool voxels) {
    SceneView view;
    view.resize(640, 400);
    view.show();
    if (!QTest::qWaitForWindowExposed(&view)) return {};
    const Scan scan = sequence_->load_scan(2);
    const GridSpec spec;
    view.show_scan(scan, spec, Ontology::default_ontology());
    const OccupancyGrid truth = read_occupancy(synth::truth_path(sequence_->root(), 2), OccupancyFormat::Occ3D, spec,
                                               Ontology::default_ontology());
    view.show_voxels(&truth, spec, occupancy_palette(Ontology::default_ontology()));
    view.set_points_visible(points);
    view.set_voxels_visible(voxels);
    return view.grab_frame();
  }

 private slots:
  void initTestCase() {
    sequence_.emplace(Sequence::open(test::synthesize_plot(tmp_.path().toStdString(), 3)));
  }

  void scan_points_by_class() { compare_with_reference(render(true, false), "scene-points"); }
  void truth_voxels_by_class() { compare_with_reference(render(false, true), "scene-truth-voxels"); }
};

int main(int argc, char** argv) {
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  TestScreenshots test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_screenshots.moc"
