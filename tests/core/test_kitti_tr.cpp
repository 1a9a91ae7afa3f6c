// calib.txt's Tr (issue 35, item 6). WildOcc takes poses.txt as os1 → world,
// as RELLIS-3D gives them, where Tr is identity; a KITTI Tr (Velodyne →
// camera 0, with the poses camera 0's) is not applied, so a sequence whose
// Tr is not identity is refused when it is opened, naming the file and why.
#include <QtTest/QtTest>

#include <filesystem>

#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
const char* kIdentity = "1 0 0 0 0 1 0 0 0 0 1 0";

std::string calib_with_tr(const std::string& tr) {
  std::string text;
  for (const char* key : {"P0", "P1", "P2", "P3"}) text += std::string(key) + ": " + kIdentity + "\n";
  return tr.empty() ? text : text + "Tr: " + tr + "\n";
}
}  // namespace

class TestKittiTr : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path seq_;

  void fresh_sequence() {
    seq_ = fs::path(tmp_.path().toStdString()) / "00000";
    fs::remove_all(fs::path(tmp_.path().toStdString()));
    test::write_small_sequence(seq_, 2);
  }

 private slots:
  // The release's calib.txt (identity Tr), one written in exponent notation,
  // one with no Tr line and none at all open as before.
  void an_identity_or_absent_tr_reads_as_before() {
    fresh_sequence();
    QCOMPARE(Sequence::open(seq_).calibration().kitti.count("Tr"), size_t(1));
    test::write_bytes(seq_ / "calib.txt", calib_with_tr("1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 "
                                                        "0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 "
                                                        "0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00"));
    QCOMPARE(Sequence::open(seq_).size(), size_t(2));
    test::write_bytes(seq_ / "calib.txt", calib_with_tr(""));
    const Sequence no_tr = Sequence::open(seq_);
    QCOMPARE(no_tr.calibration().kitti.count("Tr"), size_t(0));
    QCOMPARE(no_tr.calibration().kitti.size(), size_t(4));
    fs::remove(seq_ / "calib.txt");
    QVERIFY(Sequence::open(seq_).calibration().kitti.empty());
  }

  // KITTI odometry sequence 00's Tr (Velodyne → camera 0), a shift alone,
  // a mirror: each refused, naming the file and the reason.
  void a_tr_other_than_identity_is_refused() {
    fresh_sequence();
    const fs::path calib = seq_ / "calib.txt";
    test::write_bytes(calib, calib_with_tr("4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 "
                                           "-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 "
                                           "9.999738645903e-01 4.859485810390e-04 7.206933692422e-03 -2.921968648686e-01"));
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), calib.string() + ": Tr is not identity");
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "poses.txt");  // the reason: how poses are read
    test::write_bytes(calib, calib_with_tr("1 0 0 0.27 0 1 0 0 0 0 1 -0.08"));
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "Tr is not identity");
    test::write_bytes(calib, calib_with_tr("-1 0 0 0 0 1 0 0 0 0 1 0"));  // a mirror
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "Tr is not identity");
  }

  // The calib.txt used is the first one found: one under a calib root is
  // checked too, and named.
  void a_tr_found_under_a_calib_root_is_checked() {
    fresh_sequence();
    fs::remove(seq_ / "calib.txt");
    const fs::path root = fs::path(tmp_.path().toStdString()) / "calib_root";
    test::write_bytes(root / "00000" / "calib.txt", calib_with_tr("0 -1 0 0 1 0 0 0 0 0 1 0"));
    SequenceOpenOptions options;
    options.calib_roots.push_back(root);
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_, Ontology::default_ontology(), options),
                              (root / "00000" / "calib.txt").string() + ": Tr is not identity");
  }
};

QTEST_APPLESS_MAIN(TestKittiTr)
#include "test_kitti_tr.moc"
