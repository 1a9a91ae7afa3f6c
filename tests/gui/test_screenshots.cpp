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
#include "tests/gui/screenshot_compare.h"

using namespace wildocc;

class TestScreenshots : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  std::optional<Sequence> sequence_;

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

  void scan_points_by_class() { test::compare_with_reference(render(true, false), "scene-points"); }
  void truth_voxels_by_class() { test::compare_with_reference(render(false, true), "scene-truth-voxels"); }
};

int main(int argc, char** argv) {
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  TestScreenshots test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_screenshots.moc"
