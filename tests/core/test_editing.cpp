// Label editing in core: voxel deltas and their rules, the selection tools,
// saving with the automatic grid kept, the crash journal, propagation
// through the world frame, and the review queue.
#include <QtTest/QtTest>

#include <map>
#include <random>
#include <set>

#include "core/common/atomic_file.h"
#include "core/editing/edited_labels.h"
#include "core/editing/prelabel.h"
#include "core/editing/propagation.h"
#include "core/editing/review_campaign.h"
#include "core/editing/review_progress.h"
#include "core/editing/review_queue.h"
#include "core/editing/review_report_html.h"
#include "core/editing/voxel_edit.h"
#include "core/editing/voxel_selection.h"
#include "core/formats/labels_folder.h"
#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
GridSpec small() { return GridSpec::from_range({0, -2, -1, 4, 2, 1}, 0.2); }  // 20×20×10

OccupancyGrid two_blobs(const GridSpec& g) {
  OccupancyGrid grid(g.dims);
  for (int i = 2; i < 5; ++i)
    for (int j = 2; j < 5; ++j)
      for (int k = 0; k < 3; ++k) grid.set(i, j, k, 3);  // bush
  for (int i = 10; i < 12; ++i) grid.set(i, 10, 0, 2);  // tree, apart
  grid.set(5, 2, 0, 2);                                  // tree, touching the bush
  return grid;
}
}  // namespace

class TestEditing : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path dir() const { return fs::path(tmp_.path().toStdString()); }

 private slots:
  void an_edit_applies_reverts_and_respects_locks() {
    const GridSpec g = small();
    OccupancyGrid grid = two_blobs(g);
    const OccupancyGrid original = grid;
    const auto all = select_box(g, {0, 0, 0}, {19, 19, 9});
    EditRules rules;
    rules.locked[2] = true;  // trees are locked
    const VoxelEdit paint = make_label_edit(grid, all, 5, rules, true);
    QCOMPARE(paint.size(), size_t(27));  // the bush only: trees locked, air untouched
    paint.apply(grid);
    QCOMPARE(grid.at(3, 3, 1), uint8_t(5));
    QCOMPARE(grid.at(5, 2, 0), uint8_t(2));
    QCOMPARE(grid.at(0, 0, 0), uint8_t(0));
    paint.revert(grid);
    QVERIFY(grid == original);
    EditRules only_tree;
    only_tree.only_from = 2;
    QCOMPARE(make_label_edit(grid, all, 5, only_tree, true).size(), size_t(3));
  }

  void a_strokes_dabs_merge_into_one_change_per_voxel() {
    const GridSpec g = small();
    OccupancyGrid grid = two_blobs(g);
    const OccupancyGrid original = grid;
    VoxelEdit stroke = make_label_edit(grid, select_box(g, {2, 2, 0}, {3, 4, 2}), 4, {}, true);
    stroke.apply(grid);
    VoxelEdit dab = make_label_edit(grid, select_box(g, {3, 2, 0}, {4, 4, 2}), 6, {}, true);
    dab.apply(grid);
    stroke.merge(dab);
    QCOMPARE(stroke.size(), size_t(27));
    std::set<uint32_t> once;
    for (const auto& c : stroke.changes) QVERIFY(once.insert(c.index).second);
    OccupancyGrid replay = original;
    stroke.apply(replay);
    QVERIFY(replay == grid);
    stroke.revert(grid);
    QVERIFY(grid == original);
  }

  // Many small dabs, voxels revisited and some changed back: the merged edit
  // is what the former merge (a map of every change rebuilt per dab) gave,
  // change for change and in the same order.
  void a_long_stroke_merges_as_before() {
    const GridSpec g = small();
    OccupancyGrid grid = two_blobs(g);
    const OccupancyGrid original = grid;
    const auto former_merge = [](VoxelEdit& into, const VoxelEdit& later) {
      std::map<uint32_t, size_t> at;
      for (size_t n = 0; n < into.changes.size(); ++n) at[into.changes[n].index] = n;
      for (const auto& c : later.changes) {
        if (auto it = at.find(c.index); it != at.end()) {
          into.changes[it->second].after = c.after;
        } else {
          at[c.index] = into.changes.size();
          into.changes.push_back(c);
        }
      }
      std::erase_if(into.changes, [](const VoxelChange& c) { return c.before == c.after; });
    };
    std::mt19937 rng(5);
    VoxelEdit stroke, expected;
    for (int d = 0; d < 400; ++d) {
      std::vector<uint32_t> voxels;
      for (int n = 0; n < 6; ++n) voxels.push_back(static_cast<uint32_t>(rng() % 600));  // a corner: many repeats
      const auto label = static_cast<uint8_t>(rng() % 4);  // 0..3: voxels often return to what they were
      const VoxelEdit dab = make_label_edit(grid, voxels, label, {}, false);
      dab.apply(grid);
      stroke.merge(dab);
      former_merge(expected, dab);
      if (d == 200) stroke = VoxelEdit(stroke);  // a copy starts without the merge's index and still merges right
      if (d % 50 == 0) QCOMPARE(stroke.changes, expected.changes);
    }
    QCOMPARE(stroke.changes, expected.changes);
    // One change per voxel: from its label before the stroke to its label now.
    std::set<uint32_t> once;
    for (const auto& c : stroke.changes) {
      QVERIFY(once.insert(c.index).second);
      QCOMPARE(c.before, original.labels()[c.index]);
      QCOMPARE(c.after, grid.labels()[c.index]);
    }
    size_t differ = 0;
    for (size_t v = 0; v < grid.size(); ++v) differ += grid.labels()[v] != original.labels()[v];
    QCOMPARE(stroke.size(), differ);
    QVERIFY(differ > 50);
  }

  // A long stroke (20 000 dabs into a 20 000-voxel edit): one change per
  // voxel, each keeping its first `before` and its last `after`. (Its cost is
  // bench_edit's to show; the old merge rebuilt a map of every change per dab.)
  void a_long_stroke_keeps_one_change_per_voxel() {
    VoxelEdit stroke;
    for (uint32_t v = 0; v < 20000; ++v) stroke.changes.push_back({v, 1, 2});
    for (uint32_t d = 0; d < 20000; ++d) {
      VoxelEdit dab;
      dab.changes.push_back({20000 + d, 0, 3});   // a new voxel
      dab.changes.push_back({d, 2, 4});           // a voxel the stroke already holds
      stroke.merge(dab);
    }
    QCOMPARE(stroke.size(), size_t(40000));
    QCOMPARE(stroke.changes[7], (VoxelChange{7, 1, 4}));
    QCOMPARE(stroke.changes[20007], (VoxelChange{20007, 0, 3}));
  }

  // One decision for every tool: a voxel of a class changes only where the
  // view shows it; air only inside the z-slice and the clipping box.
  void the_rules_keep_edits_to_what_the_view_shows() {
    const GridSpec g = small();
    const OccupancyGrid grid = two_blobs(g);
    const auto all = select_box(g, {0, 0, 0}, {19, 19, 9});
    EditRules hide_bush;
    hide_bush.view.visible[3] = false;
    const VoxelEdit paint = make_label_edit(grid, all, 5, hide_bush, true);
    QCOMPARE(paint.size(), size_t(3));  // the three tree voxels
    for (const auto& c : paint.changes) QCOMPARE(c.before, uint8_t(2));
    EditRules slice;
    slice.view.k_max = 1;
    const VoxelEdit fill = make_label_edit(grid, all, 5, slice, false);
    for (const auto& c : fill.changes) QVERIFY(g.unravel(c.index)[2] <= 1);
    QCOMPARE(fill.size(), size_t(20 * 20 * 2));  // every voxel of layers 0 and 1, air included
    EditRules box;
    box.view.box_min = {3, 3, 0};
    box.view.box_max = {19, 19, 9};
    const VoxelEdit erase = make_label_edit(grid, all, 0, box, true);
    QCOMPARE(erase.size(), size_t(2 * 2 * 3 + 2));  // the bush's i, j ∈ {3, 4} and the tree apart
    for (const auto& c : erase.changes) QVERIFY(g.unravel(c.index)[0] >= 3 && g.unravel(c.index)[1] >= 3);
    // Ignore is never drawn: a brush leaves it, a fill inside the view takes it.
    OccupancyGrid with_ignore = grid;
    with_ignore.set(0, 0, 0, kIgnore);
    const uint32_t ignored = static_cast<uint32_t>(g.linear_index(0, 0, 0));
    QVERIFY(make_label_edit(with_ignore, {ignored}, 5, {}, true).empty());
    QCOMPARE(make_label_edit(with_ignore, {ignored}, 5, {}, false).size(), size_t(1));
    // A flood fill does not reach through the clipped layer k = 1 to the bush's top.
    VoxelFilter no_middle;
    no_middle.box_max = {19, 19, 0};
    QCOMPARE(flood_fill(grid, g, {3, 3, 0}, no_middle).size(), size_t(9));
  }

  // Accepting the prediction: voxels take its label, occupied or empty,
  // under the same rules.
  void a_prediction_edit_takes_the_prediction_where_the_rules_allow() {
    const GridSpec g = small();
    const OccupancyGrid grid = two_blobs(g);
    OccupancyGrid prediction = grid;
    prediction.set(3, 3, 1, 4);   // relabel a bush voxel
    prediction.set(10, 10, 0, 0); // remove a tree voxel
    prediction.set(0, 0, 5, 6);   // add a barrier voxel in the air
    const auto all = select_box(g, {0, 0, 0}, {19, 19, 9});
    VoxelEdit accept = make_prediction_edit(grid, prediction, all, {});
    QCOMPARE(accept.size(), size_t(3));
    OccupancyGrid edited = grid;
    accept.apply(edited);
    QVERIFY(edited == prediction);
    EditRules rules;
    rules.locked[2] = true;  // the tree
    rules.view.k_max = 4;    // the new barrier is above the slice
    accept = make_prediction_edit(grid, prediction, all, rules);
    QCOMPARE(accept.size(), size_t(1));
    QCOMPARE(accept.changes[0], (VoxelChange{static_cast<uint32_t>(g.linear_index(3, 3, 1)), 3, 4}));
    QVERIFY(make_prediction_edit(grid, OccupancyGrid({2, 2, 2}), all, {}).empty());  // another grid's dims
  }

  void the_tools_select_what_they_should() {
    const GridSpec g = small();
    const OccupancyGrid grid = two_blobs(g);
    // The bush and the tree voxel touching it are different classes: the fill stops at the tree.
    QCOMPARE(flood_fill(grid, g, {3, 3, 1}).size(), size_t(27));
    QCOMPARE(flood_fill(grid, g, {10, 10, 0}).size(), size_t(2));
    QCOMPARE(select_sphere(g, g.center(10, 10, 5), 1.0).size(), size_t(7));  // the centre and its 6 neighbours
    QCOMPARE(select_sphere(g, g.center(10, 10, 5), 0.5).size(), size_t(1));
    QCOMPARE(select_column(grid, g, 3, 3, false).size(), size_t(3));  // k 0..2
    QCOMPARE(select_column(grid, g, 3, 3, true).size(), size_t(10));
    QVERIFY(select_column(grid, g, 0, 0, false).empty());
    QCOMPARE(select_box(g, {18, 18, 8}, {30, 30, 30}).size(), size_t(8));  // clamped
    // A ray along +x at the bush's height stops in front of it.
    const auto before = voxel_before_hit(grid, g, {}, g.center(0, 3, 1), {1, 0, 0});
    QVERIFY(before);
    QCOMPARE(*before, (VoxelIndex{1, 3, 1}));
  }

  void a_screen_polygon_selects_voxels_whose_centres_fall_inside() {
    const GridSpec g = small();
    const OccupancyGrid grid = two_blobs(g);
    // Looking straight down, orthographic, 10 px per metre: pixel x grows
    // with ego x, pixel y with −ego y.
    ScreenCamera camera;
    camera.width = camera.height = 100;
    camera.ego_to_clip << 0.2, 0, 0, -1,  //
        0, 0.2, 0, 0,                    //
        0, 0, -0.1, 0,                   //
        0, 0, 0, 1;
    camera.eye = {2, 0, 50};
    const auto at = [&](int i, int j) { return *camera.project(g.center(i, j, 0)); };
    QVERIFY((at(10, 10) - Eigen::Vector2d(21.0, 49.0)).norm() < 1e-9);
    // A rectangle around the bush's footprint only.
    const Eigen::Vector2d a = at(2, 2) - Eigen::Vector2d(1, -1), b = at(4, 4) + Eigen::Vector2d(1, -1);
    const std::vector<Eigen::Vector2d> rect{{a.x(), a.y()}, {b.x(), a.y()}, {b.x(), b.y()}, {a.x(), b.y()}};
    const auto all_depth = select_in_polygon(grid, g, {}, camera, rect, false);
    QCOMPARE(all_depth.size(), size_t(27));
    // Seen from above only the top layer (k = 2) is front-most.
    // The eye is far above but not at infinity: the ray to an outer centre may clip a neighbour, so
    // the top layer's 9 are required and nothing below the top layer is allowed.
    const auto front = select_in_polygon(grid, g, {}, camera, rect, true);
    QVERIFY(!front.empty());
    for (uint32_t v : front) QCOMPARE(g.unravel(v)[2], 2);
    QCOMPARE(front.size(), size_t(9));
    QVERIFY(polygon_contains(rect, (a + b) / 2));
    QVERIFY(!polygon_contains(rect, b + Eigen::Vector2d(5, 5)));
  }

  void saving_keeps_the_automatic_grid_and_writes_provenance() {
    const GridSpec g = small();
    const Ontology& ontology = Ontology::default_ontology();
    const OccupancyGrid automatic = two_blobs(g);
    write_occupancy(edited_path(dir(), 7), automatic, OccupancyFormat::WildOcc, g, ontology);
    OccupancyGrid edited = automatic;
    std::vector<uint8_t> provenance(edited.size(), kFromVote);
    for (uint32_t v : flood_fill(edited, g, {10, 10, 0})) {
      edited.labels()[v] = 0;
      provenance[v] = kManualEdit;
    }
    save_edited_scan(dir(), 7, g, edited, provenance);
    QVERIFY(read_occupancy(edited_path(dir(), 7), OccupancyFormat::WildOcc, g, ontology) == edited);
    QVERIFY(read_occupancy(automatic_path(dir(), 7), OccupancyFormat::WildOcc, g, ontology) == automatic);
    QCOMPARE(read_provenance(dir(), 7, edited.size()), provenance);
    // A second save keeps the first automatic grid, not the edited one.
    edited.set(0, 0, 0, 4);
    save_edited_scan(dir(), 7, g, edited, provenance);
    QVERIFY(read_occupancy(automatic_path(dir(), 7), OccupancyFormat::WildOcc, g, ontology) == automatic);
  }

  void a_journal_round_trips_and_a_damaged_one_is_refused() {
    const GridSpec g = small();
    const OccupancyGrid saved = two_blobs(g);
    OccupancyGrid current = saved;
    std::vector<uint8_t> saved_kind(saved.size(), kFromVote), kind = saved_kind;
    current.set(3, 3, 1, 7);
    kind[g.linear_index(3, 3, 1)] = kManualEdit;
    const fs::path file = journal_path(dir(), 9);
    write_journal(file, saved, current, saved_kind, kind);
    const Journal j = read_journal(file, saved.size());
    QCOMPARE(j.base_hash, grid_hash(saved));
    QCOMPARE(j.entries.size(), size_t(1));
    QCOMPARE(j.entries[0].label, uint8_t(7));
    QCOMPARE(journaled_frames(dir()), std::vector<uint32_t>{9});
    std::string bytes = read_file(file);
    write_file_atomically(file, bytes.substr(0, bytes.size() - 3));
    WILDOCC_EXPECT_DATA_ERROR(read_journal(file, saved.size()), "truncated");
    bytes[20] ^= 0x5A;
    write_file_atomically(file, bytes);
    WILDOCC_EXPECT_DATA_ERROR(read_journal(file, saved.size()), "checksum");
  }

  void an_edit_carried_through_the_world_lands_on_the_same_place() {
    const GridSpec g = small();
    OccupancyGrid source = two_blobs(g);
    // The target scan was taken 0.6 m (3 voxels) further ahead: the same
    // world voxels sit 3 indices lower in x.
    Eigen::Isometry3d source_pose = Eigen::Isometry3d::Identity(), target_pose = Eigen::Isometry3d::Identity();
    target_pose.translation() = Eigen::Vector3d(0.6, 0, 0);
    OccupancyGrid target(g.dims);
    for (size_t v = 0; v < source.size(); ++v) {
      const VoxelIndex s = g.unravel(v);
      if (s[0] >= 3 && source.labels()[v]) target.set(s[0] - 3, s[1], s[2], source.labels()[v]);
    }
    target.set(0, 15, 0, 3);  // a bush voxel elsewhere: must not change
    const VoxelEdit erase = make_label_edit(source, flood_fill(source, g, {3, 3, 1}), 0, {}, true);
    const VoxelEdit carried = carry_edit(erase, g, source_pose, target_pose, target, {});
    // Bush columns i = 2 fall outside the target grid (i = −1); i = 3, 4 → 0, 1.
    QCOMPARE(carried.size(), size_t(18));
    for (const auto& c : carried.changes) {
      QCOMPARE(c.before, uint8_t(3));
      QCOMPARE(c.after, uint8_t(0));
      QVERIFY(g.unravel(c.index)[0] <= 1 && g.unravel(c.index)[1] <= 4);
    }
    EditRules locked;
    locked.locked[3] = true;
    QVERIFY(carry_edit(erase, g, source_pose, target_pose, target, locked).empty());
  }

  void the_review_queue_lists_unsure_voxels_first() {
    const auto queue = low_confidence_voxels({5, 9, 12, 40}, {0.9f, 0.3f, 0.5f, 0.2f}, 0.6f);
    QCOMPARE(queue.size(), size_t(3));
    QCOMPARE(queue[0].voxel, uint32_t(40));
    QCOMPARE(queue[1].voxel, uint32_t(9));
    QCOMPARE(queue[2].voxel, uint32_t(12));
  }

  // The review file round-trips; an index that is not a whole uint32 (a
  // float, a negative or too large number) or a scan key that is not digits
  // is refused with the file's name, not converted (fuzz_review_progress).
  void review_progress_refuses_indices_that_are_not_whole_numbers() {
    QTemporaryDir dir;
    const std::filesystem::path file = std::filesystem::path(dir.path().toStdString()) / "review.json";
    ReviewProgress progress;
    progress.mark(3, 4294967295u, ReviewMark::Done);
    progress.mark(3, 17, ReviewMark::Skipped);
    write_review_progress(file, progress);
    QVERIFY(read_review_progress(file) == progress);
    for (const std::string bad : {"{\"format\": \"wildocc-review-1\", \"scans\": {\"000001\": {\"done\": [0.5], \"skipped\": []}}}",
                                  "{\"format\": \"wildocc-review-1\", \"scans\": {\"000001\": {\"done\": [1e125], \"skipped\": []}}}",
                                  "{\"format\": \"wildocc-review-1\", \"scans\": {\"000001\": {\"done\": [-3], \"skipped\": []}}}",
                                  "{\"format\": \"wildocc-review-1\", \"scans\": {\"000001\": {\"done\": [4294967296], \"skipped\": []}}}",
                                  "{\"format\": \"wildocc-review-1\", \"scans\": {\"00001?\": {\"done\": [1], \"skipped\": []}}}"}) {
      test::write_bytes(file, bad);
      try {
        read_review_progress(file);
        QFAIL(("accepted: " + bad).c_str());
      } catch (const DataError& e) {
        QVERIFY2(std::string(e.what()).find("review.json") != std::string::npos, e.what());
      }
    }
  }

  // Scan verdicts round-trip (with the voxel marks, format -2; a -1 file is
  // still read); a bad status is refused. A spot-check sample is the same
  // for the same seed, one scan from each run of consecutive scans.
  void review_verdicts_round_trip_and_samples_are_reproducible() {
    QTemporaryDir dir;
    const std::filesystem::path file = std::filesystem::path(dir.path().toStdString()) / "review.json";
    ReviewProgress progress;
    progress.mark(3, 17, ReviewMark::Done);
    progress.set_verdict(3, verdict_now(ScanStatus::Rejected, "ana", "a \"wall\", cut off"));
    progress.set_verdict(5, verdict_now(ScanStatus::Accepted, "bo"));
    write_review_progress(file, progress);
    const ReviewProgress back = read_review_progress(file);
    QVERIFY(back == progress);
    QCOMPARE(back.verdict(3).comment, std::string("a \"wall\", cut off"));
    QCOMPARE(back.verdict(4).status, ScanStatus::Unreviewed);
    QVERIFY(back.verdict(5).when.size() == 20 && back.verdict(5).when.back() == 'Z');
    test::write_bytes(file, "{\"format\": \"wildocc-review-1\", \"scans\": {\"000001\": {\"done\": [4], \"skipped\": []}}}");
    QCOMPARE(read_review_progress(file).mark_of(1, 4), ReviewMark::Done);
    test::write_bytes(file, "{\"format\": \"wildocc-review-2\", \"scans\": {}, \"verdicts\": {\"000001\": {\"status\": \"maybe\", "
                            "\"user\": \"a\", \"when\": \"\", \"comment\": \"\"}}}");
    QVERIFY_EXCEPTION_THROWN(read_review_progress(file), DataError);

    std::vector<std::string> stems;
    for (int n = 0; n < 200; ++n) stems.push_back(std::to_string(100000 + n));
    const auto a = review_sample(stems, 5, 11), b = review_sample(stems, 5, 11), c = review_sample(stems, 5, 12);
    QCOMPARE(a.size(), size_t(10));
    QVERIFY(a == b);
    QVERIFY(a != c);
    for (size_t s = 0; s < a.size(); ++s) {  // one from each run of 20
      const int n = std::stoi(a[s]) - 100000;
      QVERIFY(n >= static_cast<int>(20 * s) && n < static_cast<int>(20 * (s + 1)));
    }
    QCOMPARE(review_sample(stems, 0.1, 1).size(), size_t(1));
    QVERIFY_EXCEPTION_THROWN(review_sample(stems, 0, 1), Error);
  }

  // The HTML report: one self-contained page (no script, nothing fetched),
  // a strip of one rect a scan in order, coloured by status, with a tooltip;
  // the table; every user text escaped.
  void the_html_report_shows_each_scan_and_escapes_user_text() {
    QTemporaryDir tmp;
    const fs::path labels = fs::path(tmp.path().toStdString()) / "labels";
    fs::create_directories(labels);
    const GridSpec g = small();
    for (uint32_t frame : {3u, 4u, 7u})
      write_occupancy(edited_path(labels, frame), two_blobs(g), OccupancyFormat::WildOcc, g,
                      Ontology::default_ontology());
    ReviewProgress progress;
    progress.set_verdict(4, {ScanStatus::Rejected, "ana & 'bo'", "2026-12-24T09:40:00Z", "<b>&\"x\""});
    progress.set_verdict(7, {ScanStatus::Accepted, "bo", "2026-12-24T09:45:00Z", ""});
    progress.add_seconds(4, 125);
    write_review_progress(review_progress_path(labels), progress);
    const std::string html = review_report_html(review_rows(labels), "<my labels>");
    const auto count = [&](const std::string& text) {
      size_t n = 0;
      for (size_t at = html.find(text); at != std::string::npos; at = html.find(text, at + 1)) ++n;
      return n;
    };
    QCOMPARE(count("<rect "), size_t(3));
    // In the scans' order: 000003 unreviewed, 000004 rejected, 000007 accepted.
    QVERIFY(html.find("<rect x=\"0\" y=\"0\" width=\"1\" height=\"1\" fill=\"#b8b8b8\"><title>000003: "
                      "unreviewed</title></rect>") != std::string::npos);
    QVERIFY(html.find("<rect x=\"1\" y=\"0\" width=\"1\" height=\"1\" fill=\"#d0312d\"><title>000004: "
                      "rejected by ana &amp; "
                      "&#39;bo&#39; (2026-12-24T09:40:00Z): &lt;b&gt;&amp;&quot;x&quot;</title></rect>") !=
            std::string::npos);
    QVERIFY(
        html.find(
            "<rect x=\"2\" y=\"0\" width=\"1\" height=\"1\" fill=\"#2e9e44\"><title>000007: accepted by bo "
            "(2026-12-24T09:45:00Z)</title></rect>") != std::string::npos);
    QVERIFY2(html.find("<b>&\"x\"") == std::string::npos, "an unescaped comment");
    QCOMPARE(count("&lt;b&gt;&amp;&quot;x&quot;"), size_t(2));  // the tooltip and the table
    QVERIFY(html.find("<title>Review campaign: &lt;my labels&gt;</title>") != std::string::npos);
    QVERIFY(html.find(review_summary(review_rows(labels)).substr(0, 20)) != std::string::npos);
    QCOMPARE(count("<tr class="), size_t(3));
    QVERIFY(html.find("<td>000004</td><td class=\"s\">rejected</td><td>ana &amp; "
                      "&#39;bo&#39;</td><td>2026-12-24T09:40:00Z</td>"
                      "<td class=\"n\">2:05</td>") != std::string::npos);
    QVERIFY(html.find("mIoU") == std::string::npos);  // no per_scan.csv: no score columns
    for (const char* external : {"<script", "src=", "href=", "<link", "url("})
      QVERIFY2(html.find(external) == std::string::npos, external);
    // With eval --per-scan's CSV in the folder, the scores where a scan has them.
    test::write_bytes(labels / "per_scan.csv", "sequence,stem,miou,rayiou\n,000004,0.5,0.75\n");
    const std::string scored = review_report_html(review_rows(labels), "labels");
    QVERIFY(scored.find("<th>mIoU</th><th>RayIoU</th>") != std::string::npos);
    QVERIFY(scored.find("<td class=\"n\">0.500</td><td class=\"n\">0.750</td></tr>") != std::string::npos);
    QVERIFY(scored.find("<td class=\"n\"></td><td class=\"n\"></td></tr>") !=
            std::string::npos);  // 000003, 000007
  }

  // Pre-labels fill only voxels that are empty, unobserved and not edited by
  // hand; every other voxel stays as it was (counted), the automatic grid is
  // kept, the filled voxels are marked accepted prediction.
  void prelabels_change_no_observed_or_hand_edited_voxel() {
    QTemporaryDir tmp;
    const std::filesystem::path labels = std::filesystem::path(tmp.path().toStdString()) / "labels",
                                pred = std::filesystem::path(tmp.path().toStdString()) / "pred";
    std::filesystem::create_directories(labels);
    std::filesystem::create_directories(pred);
    const GridSpec spec = GridSpec::paper_default();
    const Ontology& ontology = Ontology::default_ontology();
    OccupancyGrid grid(spec.dims), prediction(spec.dims);
    std::vector<uint8_t> observed(grid.size(), 0);
    std::mt19937 rng(5);
    for (size_t v = 0; v < grid.size(); ++v) {
      if (rng() % 10 == 0) grid.labels()[v] = 1;
      observed[v] = rng() % 2;
      if (rng() % 4 == 0) prediction.labels()[v] = static_cast<uint8_t>(1 + rng() % 7);
    }
    write_occupancy(labels / "000000.npy", grid, OccupancyFormat::WildOcc, spec, ontology);
    write_npz(labels / "000000_masks.npz", {{"mask_lidar", make_npy("|u1", {100, 100, 40}, observed)}});
    // A person cleared some voxels the prediction fills: they stay cleared.
    std::vector<uint8_t> provenance(grid.size(), kFromVote);
    for (size_t v = 0; v < grid.size(); v += 97) provenance[v] = kManualEdit;
    save_edited_scan(labels, 0, spec, grid, provenance);
    record_labels_folder(labels, OccupancyFormat::WildOcc, spec);
    write_occupancy(pred / "000000.npy", prediction, OccupancyFormat::WildOcc, spec, ontology);
    const PrelabelReport report = prelabel_folder(labels, pred);
    const OccupancyGrid after = read_occupancy(labels / "000000.npy", OccupancyFormat::WildOcc, spec, ontology);
    const std::vector<uint8_t> marks = read_provenance(labels, 0, grid.size());
    size_t filled = 0, wrong = 0;
    for (size_t v = 0; v < grid.size(); ++v) {
      const bool may = grid.labels()[v] == kEmpty && !observed[v] && provenance[v] != kManualEdit && prediction.labels()[v] != kEmpty;
      if (may) {
        filled += after.labels()[v] == prediction.labels()[v] && marks[v] == kAcceptedPrediction;
      } else {
        wrong += after.labels()[v] != grid.labels()[v] || marks[v] != provenance[v];
      }
    }
    qInfo("%llu voxels filled; kept %llu observed, %llu hand-edited", static_cast<unsigned long long>(report.voxels_filled),
          static_cast<unsigned long long>(report.kept_observed), static_cast<unsigned long long>(report.kept_hand));
    QCOMPARE(wrong, size_t(0));
    QVERIFY(filled > 10000);
    QCOMPARE(static_cast<size_t>(report.voxels_filled), filled);
    QVERIFY(report.kept_observed > 10000 && report.kept_hand > 100);
    QVERIFY(std::filesystem::exists(labels / "000000.auto.npy"));
    // Without mask_lidar the scan is skipped, and said so.
    std::filesystem::remove(labels / "000000_masks.npz");
    const PrelabelReport none = prelabel_folder(labels, pred);
    QCOMPARE(none.voxels_filled, uint64_t(0));
    QCOMPARE(none.skipped.size(), size_t(1));
  }
};

QTEST_GUILESS_MAIN(TestEditing)
#include "test_editing.moc"
