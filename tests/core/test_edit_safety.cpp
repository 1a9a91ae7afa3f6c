// The rules of core/editing/edited_scans.h and core/common/folder_lock.h that
// keep a labeller's work (issue 34): a scan that fails to read leaves nothing
// behind; Save As marks nothing saved until every file is written and takes
// the old folder's journals of its edits with it; the journal removes only
// journals it wrote; a lock file one may only read still locks, and a folder
// with no lock to be had says so.
#include <QtTest/QtTest>

#include <filesystem>

#include "core/common/folder_lock.h"
#include "core/editing/edited_labels.h"
#include "core/editing/edited_scans.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
GridSpec small() {
  return GridSpec::from_range({0, -2, -1, 4, 2, 1}, 0.2);
}  // 20×20×10

OccupancyGrid grid_of(uint8_t label) {
  OccupancyGrid g(small().dims);
  g.set(3, 3, 3, label);
  return g;
}

OccupancyGrid on_disk(const fs::path& file) {
  return read_occupancy(file, OccupancyFormat::WildOcc, small(), Ontology::default_ontology());
}

// One voxel changed to `label`.
VoxelEdit relabel(const OccupancyGrid& g, uint32_t voxel, uint8_t label) {
  VoxelEdit e;
  e.changes.push_back({voxel, g.labels()[voxel], label});
  return e;
}

VoxelEdit edit(EditedScans& scans, size_t index, uint8_t label) {
  VoxelEdit e = relabel(scans.scan(index).current, 7, label);
  scans.apply(index, e, {kManualEdit}, true);
  return e;
}
}  // namespace

class TestEditSafety : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root_;
  std::optional<Sequence> sequence_;
  int folders_ = 0;

  // A labels folder of the sequence: scan n holds label 1 + n % 5 at one voxel.
  fs::path fresh_labels() {
    const fs::path dir = root_.parent_path() / ("labels" + std::to_string(folders_++));
    fs::create_directories(dir);
    for (size_t n = 0; n < sequence_->size(); ++n)
      write_occupancy(edited_path(dir, sequence_->frame(n)), grid_of(static_cast<uint8_t>(1 + n % 5)),
                      OccupancyFormat::WildOcc, small(), Ontology::default_ontology());
    test::write_bytes(dir / "grid.yaml", small().to_yaml());
    return dir;
  }
  EditedScans open(const fs::path& dir) {
    return EditedScans(*sequence_, dir, small(), OccupancyFormat::WildOcc);
  }
  uint32_t frame(size_t n) const { return sequence_->frame(n); }

 private slots:
  void initTestCase() {
    root_ = fs::path(tmp_.path().toStdString()) / "seq";
    test::write_small_sequence(root_, 6);
    sequence_.emplace(Sequence::open(root_));
  }

  // Fault 1: a scan whose file is not a grid throws, and leaves no entry that
  // dirty(), the journal or save() would trip over; scan 5's edit saves.
  void a_scan_that_fails_to_read_leaves_nothing_behind() {
    const fs::path dir = fresh_labels();
    test::write_bytes(edited_path(dir, frame(3)), "\x93NUMPY garbage");
    EditedScans scans = open(dir);
    WILDOCC_EXPECT_DATA_ERROR(scans.scan(3), "000003.npy");
    edit(scans, 5, 4);
    QVERIFY(scans.dirty());
    QCOMPARE(scans.dirty_scans(), std::vector<size_t>{5});
    scans.write_journals();
    QVERIFY(fs::exists(journal_path(dir, frame(5))));
    scans.save();
    QVERIFY(!scans.dirty());
    QCOMPARE(on_disk(edited_path(dir, frame(5))).labels()[7], uint8_t(4));
    WILDOCC_EXPECT_DATA_ERROR(scans.scan(3), "000003.npy");  // still refused, still nothing behind
  }

  // Fault 2: a Save As that fails at the second scan's side file marks no
  // scan saved and leaves editing in the old folder.
  void a_failed_save_as_marks_nothing_saved() {
    const fs::path dir = fresh_labels(), elsewhere = dir.parent_path() / "save-as-fails";
    EditedScans scans = open(dir);
    edit(scans, 1, 4);
    edit(scans, 2, 4);
    qputenv("WILDOCC_FAIL_WRITES", "000002_provenance");
    WILDOCC_EXPECT_DATA_ERROR(scans.save_as(elsewhere), "000002_provenance");
    qunsetenv("WILDOCC_FAIL_WRITES");
    QCOMPARE(scans.dirty_scans(), (std::vector<size_t>{1, 2}));
    QCOMPARE(scans.folder(), dir);
    QCOMPARE(on_disk(edited_path(dir, frame(1))).labels()[7], uint8_t(0));
    scans.save();
    QCOMPARE(on_disk(edited_path(dir, frame(1))).labels()[7], uint8_t(4));
    QCOMPARE(on_disk(edited_path(dir, frame(2))).labels()[7], uint8_t(4));
  }

  // Fault 3: a crash journal left by an earlier studio survives this one's
  // journal passes over viewed (clean) scans; this one's own journal of an
  // edit undone is removed.
  void the_journal_removes_only_the_journals_it_wrote() {
    const fs::path dir = fresh_labels();
    const OccupancyGrid saved = grid_of(2), edited = [] {
      OccupancyGrid g = grid_of(2);
      g.labels()[9] = 5;
      return g;
    }();
    const std::vector<uint8_t> vote(saved.size(), kFromVote);
    write_journal(journal_path(dir, frame(1)), saved, edited, vote, vote);
    EditedScans scans = open(dir);
    scans.scan(1);  // viewed, not edited
    const VoxelEdit painted = edit(scans, 0, 4);
    scans.write_journals();
    QVERIFY(fs::exists(journal_path(dir, frame(0))));
    QVERIFY(fs::exists(journal_path(dir, frame(1))));
    scans.apply(0, painted, {kFromVote}, false);  // undone
    scans.write_journals();
    QVERIFY(!fs::exists(journal_path(dir, frame(0))));
    QVERIFY(fs::exists(journal_path(dir, frame(1))));
    QCOMPARE(scans.journaled_scans(), std::vector<size_t>{1});
  }

  // Fault 12: Save As writes every file anew (synced, byte for byte), takes
  // the old folder's journal of the edit it saved, and counts the scans.
  void save_as_copies_every_file_and_leaves_no_journal_behind() {
    const fs::path dir = fresh_labels(), elsewhere = dir.parent_path() / "saved-as";
    EditedScans scans = open(dir);
    edit(scans, 0, 4);
    scans.write_journals();
    QVERIFY(fs::exists(journal_path(dir, frame(0))));
    QCOMPARE(scans.save_as(elsewhere), sequence_->size());
    QVERIFY(!scans.dirty());
    QCOMPARE(scans.folder(), elsewhere);
    QVERIFY(!fs::exists(journal_path(dir, frame(0))));
    QCOMPARE(on_disk(edited_path(elsewhere, frame(0))).labels()[7], uint8_t(4));
    QCOMPARE(on_disk(edited_path(dir, frame(0))).labels()[7], uint8_t(0));
    for (size_t n = 1; n < sequence_->size(); ++n)
      QCOMPARE(test::read_bytes(edited_path(elsewhere, frame(n))),
               test::read_bytes(edited_path(dir, frame(n))));
    QCOMPARE(test::read_bytes(elsewhere / "grid.yaml"), test::read_bytes(dir / "grid.yaml"));
    QVERIFY_EXCEPTION_THROWN(scans.save_as(elsewhere), Error);  // not empty now
  }

  // Fault 4: a lock file this user may only read (a group-shared folder) is
  // opened read-only and locked all the same; flock failing (NFS without
  // locks) is LockUnavailable, not "busy" and not silence.
  void a_read_only_lock_file_still_locks_and_no_lock_is_said() {
    const fs::path dir = fresh_labels();
    FolderLock::acquire(dir, "the folder's first writer");  // its lock file stays, released
    qputenv("WILDOCC_FAIL_LOCK", "open");
    std::optional<FolderLock> lock = FolderLock::try_acquire(dir, "wildocc-studio");
    qunsetenv("WILDOCC_FAIL_LOCK");
    QVERIFY(lock);
    const auto holder = FolderLock::holder_of(dir);  // a second open of the file sees it held
    QVERIFY(holder);
    QCOMPARE(holder->program,
             std::string("the folder's first writer"));  // a read-only file keeps the old name
    lock.reset();
    QVERIFY(!FolderLock::holder_of(dir));
    qputenv("WILDOCC_FAIL_LOCK", "flock");
    bool unavailable = false;
    try {
      FolderLock::try_acquire(dir, "wildocc-studio");
    } catch (const LockUnavailable& e) {
      unavailable = std::string(e.what()).find("cannot lock") != std::string::npos;
    }
    qunsetenv("WILDOCC_FAIL_LOCK");
    QVERIFY(unavailable);
  }
};

QTEST_GUILESS_MAIN(TestEditSafety)
#include "test_edit_safety.moc"
