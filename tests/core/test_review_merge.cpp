// Offline copies of a labels folder merged back (issue 39, item 6;
// core/editing/review_merge.h): edits of different scans come in with their
// review status; a scan edited differently in two copies, or changed in
// LABELS since the copy, is listed and its files stay byte for byte as they
// were, unless --prefer names the copy that wins; a checkout's base record
// lets edits continued from LABELS's own come in; `wildocc review merge`
// exits non-zero on a conflict.
#include <QtTest/QtTest>

#include "core/common/folder_lock.h"
#include "core/editing/edited_labels.h"
#include "core/editing/review_merge.h"
#include "core/editing/review_progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
GridSpec small() {
  return GridSpec::from_range({0, -2, -1, 4, 2, 1}, 0.2);
}  // 20×20×10

// Six scans as `generate` leaves them: a grid each (a bush block shifted by
// the frame), no side files, grid.yaml.
void write_labels(const fs::path& dir) {
  const GridSpec g = small();
  for (int frame = 0; frame < 6; ++frame) {
    OccupancyGrid grid(g.dims);
    for (int i = frame; i < frame + 4; ++i)
      for (int j = 2; j < 6; ++j) grid.set(i, j, 0, 3);
    write_occupancy(edited_path(dir, frame), grid, OccupancyFormat::WildOcc, g, Ontology::default_ontology());
  }
  record_labels_folder(dir, OccupancyFormat::WildOcc, g);
}

OccupancyGrid read_grid(const fs::path& dir, uint32_t frame) {
  return read_occupancy(edited_path(dir, frame), OccupancyFormat::WildOcc, small(),
                        Ontology::default_ontology());
}

// A hand edit saved as the studio saves it: voxels (i, 10, k) for i in [from, to) take `label`.
void edit(const fs::path& dir, uint32_t frame, int from, int to, uint8_t label, int k = 0) {
  OccupancyGrid grid = read_grid(dir, frame);
  std::vector<uint8_t> provenance = read_provenance(dir, frame, grid.size());
  for (int i = from; i < to; ++i) {
    grid.set(i, 10, k, label);
    provenance[small().linear_index(i, 10, k)] = kManualEdit;
  }
  save_edited_scan(dir, frame, small(), grid, provenance);
}

// Every file of the scan, byte for byte ("" for one that is not there).
std::string files_of(const fs::path& dir, uint32_t frame) {
  std::string all;
  for (const fs::path& f : {edited_path(dir, frame), provenance_path(dir, frame), automatic_path(dir, frame)})
    all += f.filename().string() + "=" + (fs::exists(f) ? test::read_bytes(f) : std::string()) + ";";
  return all;
}

bool same_scan(const fs::path& a, const fs::path& b, uint32_t frame) {
  return read_grid(a, frame) == read_grid(b, frame) &&
         read_provenance(a, frame, small().voxel_count()) == read_provenance(b, frame, small().voxel_count());
}

void judge(const fs::path& dir, uint32_t frame, ScanStatus status, const std::string& user,
           const std::string& when, double seconds, const std::string& comment = {}) {
  ReviewProgress progress = read_review_progress(review_progress_path(dir));
  progress.set_verdict(frame, {status, user, when, comment});
  progress.add_seconds(frame, seconds);
  write_review_progress(review_progress_path(dir), progress);
}

const MergeConflict* conflict_of(const ReviewMergeResult& r, const std::string& stem) {
  for (const MergeConflict& c : r.conflicts)
    if (c.stem == stem) return &c;
  return nullptr;
}

QString q(const fs::path& p) {
  return QString::fromStdString(p.string());
}
}  // namespace

class TestReviewMerge : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) const { return fs::path(tmp_.path().toStdString()) / name; }

  // LABELS with two plain copies: A edits scans 1 and 3, B scans 2 and 3
  // (differently), and LABELS scan 0 after A edited it too.
  void make_campaign(const std::string& name) {
    const fs::path labels = path(name), a = path(name + "-a"), b = path(name + "-b");
    write_labels(labels);
    judge(labels, 1, ScanStatus::Rejected, "lead", "2026-12-20T08:00:00Z", 12, "before the copies");
    fs::copy(labels, a, fs::copy_options::recursive);
    fs::copy(labels, b, fs::copy_options::recursive);
    edit(a, 1, 0, 4, 5);
    edit(b, 2, 0, 4, 6);
    edit(a, 3, 0, 4, 5);
    edit(b, 3, 0, 4, 7);
    edit(a, 0, 5, 8, 5);
    edit(labels, 0, 12, 14, 6);
    judge(a, 1, ScanStatus::Accepted, "ana", "2026-12-24T09:40:00Z", 30);
    judge(b, 2, ScanStatus::Rejected, "bo", "2026-12-24T10:00:00Z", 45, "a <wall> & \"more\"");
    judge(a, 3, ScanStatus::Accepted, "ana", "2026-12-24T09:50:00Z", 20);
    ReviewProgress marks = read_review_progress(review_progress_path(a));
    marks.mark(1, 17, ReviewMark::Done);
    marks.mark(1, 18, ReviewMark::Skipped);
    write_review_progress(review_progress_path(a), marks);
  }

 private slots:
  void edits_of_different_scans_come_in_and_conflicts_are_left_alone() {
    make_campaign("labels");
    const fs::path labels = path("labels"), a = path("labels-a"), b = path("labels-b");
    const std::string scan0 = files_of(labels, 0), scan3 = files_of(labels, 3);
    const std::string pipeline1 = test::read_bytes(edited_path(labels, 1));
    const ReviewMergeResult r = merge_review_copies(labels, {a, b});
    QVERIFY(!r.ok());
    QCOMPARE(r.merged.size(), size_t(2));
    QCOMPARE(r.merged[0].stem, std::string("000001"));
    QCOMPARE(r.merged[0].copy, a.string());
    QCOMPARE(r.merged[0].voxels, uint64_t(4));
    QCOMPARE(r.merged[1].stem, std::string("000002"));
    QVERIFY(same_scan(labels, a, 1));
    QVERIFY(same_scan(labels, b, 2));
    QCOMPARE(test::read_bytes(automatic_path(labels, 1)), pipeline1);  // the pipeline's grid kept
    // Both conflicts listed, their files as they were.
    QCOMPARE(r.conflicts.size(), size_t(2));
    const MergeConflict* both = conflict_of(r, "000003");
    const MergeConflict* changed = conflict_of(r, "000000");
    QVERIFY(both && changed);
    QCOMPARE(both->kind, MergeConflictKind::CopiesDisagree);
    QCOMPARE(both->copies, (std::vector<std::string>{a.string(), b.string()}));
    QCOMPARE(changed->kind, MergeConflictKind::LabelsChanged);
    QCOMPARE(changed->copies, std::vector<std::string>{a.string()});
    QCOMPARE(files_of(labels, 0), scan0);
    QCOMPARE(files_of(labels, 3), scan3);
    // The review status of the merged scans came with them; A's verdict on scan 3 (not merged) did not.
    const ReviewProgress progress = read_review_progress(review_progress_path(labels));
    QCOMPARE(progress.verdict(1).user, std::string("ana"));
    QCOMPARE(progress.verdict(2).comment, std::string("a <wall> & \"more\""));
    QCOMPARE(progress.verdict(3).status, ScanStatus::Unreviewed);
    QCOMPARE(progress.mark_of(1, 17), ReviewMark::Done);
    QCOMPARE(progress.mark_of(1, 18), ReviewMark::Skipped);
    QCOMPARE(progress.seconds(1), 42.0);  // the larger: A's 12 from LABELS and its own 30, not 12 + 42
    QCOMPARE(progress.seconds(2), 45.0);
    QCOMPARE(progress.seconds(3), 20.0);  // time spent is counted, merged or not
    QCOMPARE(r.verdicts, size_t(2));
    QCOMPARE(r.marks, size_t(2));
    QCOMPARE(r.seconds, 30.0 + 45 + 20);

    // Run again: nothing comes in twice, the same conflicts stay.
    const std::string review = test::read_bytes(review_progress_path(labels));
    const ReviewMergeResult again = merge_review_copies(labels, {a, b});
    QVERIFY(again.merged.empty());
    QCOMPARE(again.conflicts.size(), size_t(2));
    QCOMPARE(again.verdicts + again.marks, size_t(0));
    QCOMPARE(again.seconds, 0.0);
    QCOMPARE(test::read_bytes(review_progress_path(labels)), review);
  }

  void the_preferred_copy_wins_its_conflicts() {
    make_campaign("prefer");
    const fs::path labels = path("prefer"), a = path("prefer-a"), b = path("prefer-b");
    const ReviewMergeResult r = merge_review_copies(labels, {a, b}, a);
    QVERIFY2(r.ok(), r.conflicts.empty() ? "" : r.conflicts[0].why.c_str());
    QCOMPARE(r.merged.size(), size_t(4));  // 0 and 3 from A, settled; 1 from A, 2 from B
    for (const MergedScan& m : r.merged)
      QCOMPARE(m.settled.has_value(), m.stem == "000000" || m.stem == "000003");
    QVERIFY(same_scan(labels, a, 0));
    QVERIFY(same_scan(labels, a, 3));
    QVERIFY(same_scan(labels, b, 2));
    // LABELS now holds A's scan 3: A's verdict on it came too.
    QCOMPARE(read_review_progress(review_progress_path(labels)).verdict(3).user, std::string("ana"));
    // --prefer B settles scan 3 but not scan 0, which B never changed.
    make_campaign("prefer-b-only");
    const fs::path l2 = path("prefer-b-only");
    const std::string scan0 = files_of(l2, 0);
    const ReviewMergeResult r2 =
        merge_review_copies(l2, {path("prefer-b-only-a"), path("prefer-b-only-b")}, path("prefer-b-only-b"));
    QCOMPARE(r2.conflicts.size(), size_t(1));
    QCOMPARE(r2.conflicts[0].stem, std::string("000000"));
    QCOMPARE(files_of(l2, 0), scan0);
    QVERIFY(same_scan(l2, path("prefer-b-only-b"), 3));
    QVERIFY_EXCEPTION_THROWN(merge_review_copies(l2, {path("prefer-b-only-a")}, path("prefer-b-only-b")),
                             Error);
  }

  // Without a base record a scan LABELS holds edited is a conflict even when
  // the copy only went on from LABELS's edits; a checkout's record tells the
  // two apart, and still catches LABELS changing afterwards.
  void a_checkout_records_the_base_for_edits_continued_from_labels() {
    const fs::path labels = path("base"), plain = path("base-plain"), out = path("base-out");
    write_labels(labels);
    edit(labels, 4, 0, 3, 5);                               // edited in LABELS before the copies
    test::write_bytes(journal_path(labels, 2), "unsaved");  // a crashed studio's unsaved edits of scan 2
    fs::copy(labels, plain, fs::copy_options::recursive);
    const CheckoutReport report = checkout_labels(labels, out);
    QCOMPARE(report.scans, size_t(6));
    QCOMPARE(report.left_out.size(), size_t(1));
    QVERIFY(!fs::exists(journal_path(out, 2)));
    QVERIFY(fs::exists(checkout_base_path(out)));
    QVERIFY(!fs::exists(FolderLock::lock_file(out)));
    QVERIFY_EXCEPTION_THROWN(checkout_labels(labels, out), DataError);  // not an empty folder
    for (const fs::path& copy : {plain, out}) {
      edit(copy, 4, 3, 6, 6);  // on from LABELS's edit
      edit(copy, 5, 0, 2, 6);
      edit(copy, 2, 0, 2, 6);
      edit(copy, 3, 0, 2, 6);
    }
    edit(labels, 5, 8, 9, 7);                          // LABELS after the copies
    OccupancyGrid regenerated = read_grid(labels, 3);  // and scan 3 regenerated (no provenance)
    regenerated.set(15, 15, 5, 2);
    write_occupancy(edited_path(labels, 3), regenerated, OccupancyFormat::WildOcc, small(),
                    Ontology::default_ontology());
    const std::string scan4 = files_of(labels, 4), scan5 = files_of(labels, 5), scan2 = files_of(labels, 2),
                      scan3 = files_of(labels, 3);
    const ReviewMergeResult without = merge_review_copies(labels, {plain});
    QCOMPARE(without.conflicts.size(), size_t(4));
    QVERIFY(without.merged.empty());
    QVERIFY(conflict_of(without, "000004")->why.find("has all of those edits") != std::string::npos);
    QVERIFY(conflict_of(without, "000003")->why.find("not the one the copy started from") !=
            std::string::npos);
    QCOMPARE(conflict_of(without, "000002")->kind, MergeConflictKind::UnsavedInLabels);
    QCOMPARE(files_of(labels, 4), scan4);
    QCOMPARE(files_of(labels, 3), scan3);
    const ReviewMergeResult with = merge_review_copies(labels, {out});
    QCOMPARE(with.merged.size(), size_t(1));
    QCOMPARE(with.merged[0].stem, std::string("000004"));
    QVERIFY(same_scan(labels, out, 4));
    QCOMPARE(conflict_of(with, "000005")->kind, MergeConflictKind::LabelsChanged);
    QCOMPARE(conflict_of(with, "000003")->kind, MergeConflictKind::LabelsChanged);
    QCOMPARE(files_of(labels, 5), scan5);
    QCOMPARE(files_of(labels, 3), scan3);
    // Unsaved edits in LABELS are never replaced, preferred or not.
    const ReviewMergeResult preferred = merge_review_copies(labels, {out}, out);
    QCOMPARE(preferred.conflicts.size(), size_t(1));
    QCOMPARE(preferred.conflicts[0].kind, MergeConflictKind::UnsavedInLabels);
    QCOMPARE(files_of(labels, 2), scan2);
    QVERIFY(same_scan(labels, out, 5));
    // A copy that did not change a scan LABELS changed since brings nothing of it.
    fs::remove(journal_path(labels, 2));
    const fs::path later = path("base-later");
    checkout_labels(labels, later);
    edit(labels, 1, 0, 2, 7);
    edit(later, 3, 0, 2, 7);
    edit(later, 1, 5, 6, 7);  // a scan LABELS changed since the checkout: a conflict
    const std::string scan4_now = files_of(labels, 4);
    const ReviewMergeResult r = merge_review_copies(labels, {later});
    QCOMPARE(r.merged.size(), size_t(1));
    QCOMPARE(r.merged[0].stem, std::string("000003"));
    QCOMPARE(r.conflicts.size(), size_t(1));
    QCOMPARE(r.conflicts[0].stem, std::string("000001"));
    QCOMPARE(files_of(labels, 4), scan4_now);  // held edited in the copy, unchanged there since
  }

  void a_copy_on_another_grid_or_held_by_a_studio_is_refused() {
    const fs::path labels = path("refuse"), other = path("refuse-other"), held = path("refuse-held");
    write_labels(labels);
    fs::copy(labels, other, fs::copy_options::recursive);
    fs::copy(labels, held, fs::copy_options::recursive);
    record_labels_folder(other, OccupancyFormat::WildOcc, GridSpec::paper_default());
    WILDOCC_EXPECT_DATA_ERROR(merge_review_copies(labels, {other}), "another grid");
    WILDOCC_EXPECT_DATA_ERROR(merge_review_copies(labels, {labels}), "the folder merged into");
    const auto holder = test::start_lock_holder(labels);
    QVERIFY_EXCEPTION_THROWN(merge_review_copies(labels, {held}), FolderBusy);
    holder->kill();
    holder->waitForFinished();
  }

  void the_cli_exits_non_zero_on_a_conflict() {
    QVERIFY2(!qEnvironmentVariable("WILDOCC_CLI").isEmpty(), "WILDOCC_CLI is not set");
    make_campaign("cli");
    const fs::path labels = path("cli"), a = path("cli-a"), b = path("cli-b");
    const test::ProcessResult r = test::run_cli({"review", "merge", q(a), q(b), "--into", q(labels)});
    qInfo("%s", qPrintable(r.output));
    QVERIFY2(r.code == 1, qPrintable(r.output));
    QVERIFY2(r.output.contains("conflict 000003: edited differently in") &&
                 r.output.contains("conflict 000000:") &&
                 r.output.contains("merged 000001 from " + q(a) + ": 4 voxels") &&
                 r.output.contains("2 conflicts"),
             qPrintable(r.output));
    const test::ProcessResult preferred =
        test::run_cli({"review", "merge", q(a), q(b), "--into", q(labels), "--prefer", q(b)});
    QVERIFY2(preferred.code == 1 && preferred.output.contains("merged 000003 from " + q(b)),
             qPrintable(preferred.output));
    const test::ProcessResult both =
        test::run_cli({"review", "merge", q(a), "--into", q(labels), "--prefer", q(a)});
    QVERIFY2(both.code == 0 && both.output.contains("merged 000000 from " + q(a)), qPrintable(both.output));
    const test::ProcessResult checkout =
        test::run_cli({"review", "checkout", q(labels), "--to", q(path("cli-out"))});
    QVERIFY2(checkout.code == 0 && checkout.output.contains("6 scans"), qPrintable(checkout.output));
  }
};

int main(int argc, char** argv) {
  test::hold_lock_if_asked(argc, argv);  // a_copy_..._held_by_a_studio's other process
  QCoreApplication app(argc, argv);
  TestReviewMerge test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_review_merge.moc"
