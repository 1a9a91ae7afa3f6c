// Several labellers on one labels folder (issue 39, item 5): a lock per scan
// (core/editing/scan_locks.h). Two holders exclude each other on one scan and
// not on two; a dead process's lock and a silent host's are taken over, a live
// one's is not; a lock taken over while held is noticed, and the save of its
// edits refused; two editors of one folder keep each other's saves; the review
// file keeps both labellers' verdicts; the folder is shared by studios, not by
// generate.
#include <QtTest/QtTest>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/common/folder_lock.h"
#include "core/editing/edited_labels.h"
#include "core/editing/edited_scans.h"
#include "core/editing/review_progress.h"
#include "core/editing/scan_locks.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
GridSpec small() { return GridSpec::from_range({0, -2, -1, 4, 2, 1}, 0.2); }  // 20×20×10

OccupancyGrid on_disk(const fs::path& file) {
  return read_occupancy(file, OccupancyFormat::WildOcc, small(), Ontology::default_ontology());
}

int64_t now_seconds() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string this_host() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

// A lock file as another labeller's studio writes it.
void plant_lock(const ScanLocks& locks, uint32_t frame, const std::string& user, const std::string& host, long pid,
                int64_t heartbeat) {
  const nlohmann::json j{{"user", user}, {"program", "wildocc-studio"}, {"host", host},           {"pid", pid},
                         {"token", "planted-" + user}, {"since", "2026-12-24T09:00:00Z"}, {"heartbeat", heartbeat}};
  fs::create_directories(locks.lock_path(frame).parent_path());
  test::write_bytes(locks.lock_path(frame), j.dump());
}

// The pid of a process that has ended (forked, exited, reaped).
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

void relabel(EditedScans& scans, size_t index, uint32_t voxel, uint8_t label) {
  const OccupancyGrid& g = scans.scan(index).current;
  VoxelEdit e;
  e.changes.push_back({voxel, g.labels()[voxel], label});
  scans.claim(index);
  scans.apply(index, e, {kManualEdit}, true);
}
}  // namespace

class TestScanLocks : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root_;
  std::optional<Sequence> sequence_;
  int folders_ = 0;

  fs::path fresh_labels() {
    const fs::path dir = root_.parent_path() / ("labels" + std::to_string(folders_++));
    fs::create_directories(dir);
    for (size_t n = 0; n < sequence_->size(); ++n) {
      OccupancyGrid g(small().dims);
      g.set(3, 3, 3, static_cast<uint8_t>(1 + n % 5));
      write_occupancy(edited_path(dir, sequence_->frame(n)), g, OccupancyFormat::WildOcc, small(),
                      Ontology::default_ontology());
    }
    test::write_bytes(dir / "grid.yaml", small().to_yaml());
    return dir;
  }
  std::unique_ptr<EditedScans> editor(const fs::path& dir, const std::string& user) {
    auto scans = std::make_unique<EditedScans>(*sequence_, dir, small(), OccupancyFormat::WildOcc);
    scans->share_with_labellers(user, "test");
    return scans;
  }

 private slots:
  void initTestCase() {
    root_ = fs::path(tmp_.path().toStdString()) / "seq";
    test::write_small_sequence(root_, 6);
    sequence_.emplace(Sequence::open(root_));
    qputenv("WILDOCC_SCAN_LOCK_TIMEOUT", "60");
  }

  void two_holders_exclude_each_other_on_one_scan_only() {
    const fs::path dir = fresh_labels();
    ScanLocks alice(dir, "alice", "test"), bob(dir, "bob", "test");
    QVERIFY(alice.claim(5).held);
    QVERIFY(alice.claim(5).held);  // again: still ours
    const ScanLocks::Claim refused = bob.claim(5);
    QVERIFY(!refused.held);
    QCOMPARE(refused.other->user, std::string("alice"));
    QCOMPARE(bob.other_holder(5)->user, std::string("alice"));
    QVERIFY(!alice.other_holder(5));
    QVERIFY(bob.claim(4).held);  // another scan: free
    try {
      bob.require(5);
      QFAIL("bob took alice's scan");
    } catch (const ScanHeld& e) {
      QVERIFY2(std::string(e.what()).find("alice (test, pid") != std::string::npos, e.what());
    }
    alice.release(5);
    QVERIFY(!fs::exists(alice.lock_path(5)));
    QVERIFY(bob.claim(5).held);
  }

  void a_dead_process_and_a_silent_host_are_taken_over_a_live_holder_is_not() {
    const fs::path dir = fresh_labels();
    ScanLocks bob(dir, "bob", "test");
    plant_lock(bob, 1, "ghost", this_host(), dead_pid(), now_seconds());  // killed a moment ago, heartbeat fresh
    const ScanLocks::Claim dead = bob.claim(1);
    QVERIFY(dead.held);
    QVERIFY(dead.taken_over && dead.taken_over->user == "ghost");
    plant_lock(bob, 2, "far", "another-host", 4242, now_seconds() - 600);  // silent for 10 minutes
    const ScanLocks::Claim silent = bob.claim(2);
    QVERIFY(silent.held && silent.taken_over && silent.taken_over->user == "far");
    plant_lock(bob, 3, "near", "another-host", 4242, now_seconds() - 5);  // alive, on another host
    QVERIFY(!bob.claim(3).held);
    plant_lock(bob, 4, "self", this_host(), ::getpid(), now_seconds() - 5);  // alive, this host
    QVERIFY(!bob.claim(4).held);
  }

  void a_lock_taken_over_while_held_is_noticed_and_its_save_refused() {
    const fs::path dir = fresh_labels();
    auto alice = editor(dir, "alice");
    relabel(*alice, 2, 11, 4);
    const uint32_t frame = sequence_->frame(2);
    QVERIFY(alice->locks()->holds(frame));
    plant_lock(*alice->locks(), frame, "carol", "another-host", 77, now_seconds());  // took it while alice slept
    const OccupancyGrid before = on_disk(edited_path(dir, frame));
    WILDOCC_EXPECT_DATA_ERROR(alice->save(), "taken over");
    QVERIFY(on_disk(edited_path(dir, frame)) == before);
    QVERIFY(alice->dirty());  // the edits stay in memory
    QCOMPARE(alice->locks()->heartbeat(), std::vector<uint32_t>{frame});
    QVERIFY(!alice->locks()->holds(frame));
    alice->locks()->release(frame);
    QVERIFY(fs::exists(alice->locks()->lock_path(frame)));  // carol's, not ours to remove
  }

  // Two editors of one folder: each edits its own scan and both saves are on
  // disk; the scan one holds is refused to the other, holder named; a scan
  // saved by one is read again by the other before it edits it.
  void two_editors_keep_each_others_saves() {
    const fs::path dir = fresh_labels();
    auto alice = editor(dir, "alice"), bob = editor(dir, "bob");
    alice->scan(1);  // alice looked at scan 1 before bob edited it
    relabel(*alice, 0, 7, 3);
    WILDOCC_EXPECT_DATA_ERROR(relabel(*bob, 0, 8, 2), "being edited by alice");
    QVERIFY(!bob->dirty());
    relabel(*bob, 1, 9, 5);
    bob->save();
    QVERIFY(!fs::exists(bob->locks()->lock_path(sequence_->frame(1))));  // clean again: released
    alice->save();
    QVERIFY(!fs::exists(alice->locks()->lock_path(sequence_->frame(0))));
    QCOMPARE(on_disk(edited_path(dir, sequence_->frame(0))).labels()[7], uint8_t(3));
    QCOMPARE(on_disk(edited_path(dir, sequence_->frame(1))).labels()[9], uint8_t(5));
    // alice's view of scan 1 was read before bob's save: claiming it reads bob's grid first.
    QVERIFY(alice->claim(1));
    QCOMPARE(alice->scan(1).current.labels()[9], uint8_t(5));
    VoxelEdit more;
    more.changes.push_back({10, alice->scan(1).current.labels()[10], 2});
    alice->apply(1, more, {kManualEdit}, true);
    alice->save();
    const OccupancyGrid both = on_disk(edited_path(dir, sequence_->frame(1)));
    QCOMPARE(both.labels()[9], uint8_t(5));
    QCOMPARE(both.labels()[10], uint8_t(2));
  }

  // A crash journal is offered to the next studio, unless a live labeller holds that scan (it is theirs).
  void a_live_holders_journal_is_not_offered_to_another() {
    const fs::path dir = fresh_labels();
    auto alice = editor(dir, "alice"), bob = editor(dir, "bob");
    relabel(*alice, 3, 7, 4);
    alice->write_journals();
    QVERIFY(fs::exists(journal_path(dir, sequence_->frame(3))));
    QVERIFY(bob->journaled_scans().empty());
    alice->locks()->release_all();  // as if alice's studio had died: nobody holds scan 3
    QCOMPARE(bob->journaled_scans(), std::vector<size_t>{3});
  }

  void the_review_file_keeps_both_labellers_verdicts() {
    const fs::path dir = fresh_labels();
    ReviewProgress alice, bob;
    alice.set_verdict(0, verdict_now(ScanStatus::Accepted, "alice"));
    bob.set_verdict(1, verdict_now(ScanStatus::Rejected, "bob", "posts missing"));
    alice = merge_review_progress(dir, alice, {0});
    bob = merge_review_progress(dir, bob, {1});
    alice.add_seconds(0, 12);
    alice = merge_review_progress(dir, alice, {0});  // written after bob's: bob's verdict stays
    const ReviewProgress disk = read_review_progress(review_progress_path(dir));
    QCOMPARE(disk.verdict(0).user, std::string("alice"));
    QCOMPARE(disk.verdict(1).comment, std::string("posts missing"));
    QCOMPARE(disk.seconds(0), 12.0);
    QVERIFY(alice == disk);
  }

  void studios_share_the_folder_generate_does_not() {
    const fs::path dir = fresh_labels();
    const FolderLock first = FolderLock::acquire(dir, "wildocc-studio", LockMode::Shared);
    const FolderLock second = FolderLock::acquire(dir, "wildocc-studio", LockMode::Shared);
    LockHolder holder;
    QVERIFY(!FolderLock::try_acquire(dir, "wildocc generate", &holder, LockMode::Exclusive));
    QVERIFY2(holder.program.find("shared") != std::string::npos, holder.program.c_str());
  }
};

QTEST_GUILESS_MAIN(TestScanLocks)
#include "test_scan_locks.moc"
