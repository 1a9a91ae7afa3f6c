// The ground-truth pipeline stage by stage, then end to end against the
// synthetic truth, with the bad inputs of the issue.
#include <QtTest/QtTest>
#include <cmath>
#include <thread>
#include <tbb/global_control.h>
#include <set>

#include <signal.h>
#include <unistd.h>


#include "core/common/atomic_file.h"
#include "core/common/folder_lock.h"
#include "core/common/plugin_library.h"
#include "core/common/progress.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/confusion.h"
#include "core/metrics/evaluate.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/reconstruct.h"
#include "core/pipeline/scan_record.h"
#include "core/pipeline/voxelize.h"
#include "core/pipeline/vote.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"
#include "core/synth/synth_sequence.h"
#include "core/rellis/layout.h"
#include <nlohmann/json.hpp>
#include "tests/support/cloud_along_x.h"
#include "tests/support/test_support.h"

using namespace wildocc;
using test::cloud_along_x;
namespace fs = std::filesystem;

namespace {
GridSpec small_grid() { return GridSpec::from_range({-2, -2, -1, 2, 2, 1}, 0.2); }


double iou(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  size_t both = 0, either = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    both += a[v] && b[v];
    either += a[v] || b[v];
  }
  return either ? double(both) / either : 1.0;
}

// Points on the plane z = 0 (3 × 3 m) and on a sphere of radius 0.5 m at (0, 0, 0.8), seen from above.
double surface_area(const TriangleMesh& mesh) {
  double area = 0;
  for (const auto& f : mesh.faces) {
    const auto at = [&](uint32_t v) { return Eigen::Vector3d(mesh.vertices[v][0], mesh.vertices[v][1], mesh.vertices[v][2]); };
    area += 0.5 * (at(f[1]) - at(f[0])).cross(at(f[2]) - at(f[0])).norm();
  }
  return area;
}

void plane_and_ball(std::vector<Eigen::Vector3f>& points, std::vector<Eigen::Vector3f>& origins) {
  for (float x = -1.5f; x <= 1.5f; x += 0.03f)
    for (float y = -1.5f; y <= 1.5f; y += 0.03f) {
      points.emplace_back(x, y, 0.0f);
      origins.emplace_back(0.0f, 0.0f, 3.0f);
    }
  for (int i = 0; i < 4000; ++i) {
    const double z = -1 + 2.0 * (i + 0.5) / 4000, phi = i * 2.399963;
    const double r = std::sqrt(1 - z * z);
    const Eigen::Vector3f p(0.5f * float(r * std::cos(phi)), 0.5f * float(r * std::sin(phi)), 0.8f + 0.5f * float(z));
    points.push_back(p);
    origins.push_back(p + (p - Eigen::Vector3f(0, 0, 0.8f)).normalized() * 2.0f);
  }
}
}  // namespace

class TestPipeline : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path seq_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }
  GtConfig fast_config() {
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = 7;
    c.depth_non_ground = 8;
    c.depth_single = 8;
    return c;
  }
  // For the tests of resuming, locking and faults: what is written matters, not how good it is.
  GtConfig cheap_config() {
    GtConfig c = fast_config();
    c.depth_ground = 6;
    c.depth_non_ground = 6;
    return c;
  }

 private slots:
  void initTestCase() {
    seq_ = test::synthesize_plot(path("world"), 6);
  }

  // The Poisson plugin is found from this build's tree, WILDOCC_PLUGIN_DIR
  // first; a plugin nowhere is an error naming every folder looked in.
  void plugins_are_found_in_the_build_and_a_missing_one_is_named() {
    QVERIFY(plugin_symbol("libwildocc_open3d_poisson.so", "wildocc_open3d_poisson_solve", "wildocc") != nullptr);
    qputenv("WILDOCC_PLUGIN_DIR", QByteArray::fromStdString(path("plugins").string()));
    const std::string searched = plugin_search_path();
    QVERIFY2(searched.starts_with(path("plugins").string() + ":"), searched.c_str());
    std::string message;
    try {
      plugin_symbol("libwildocc_absent.so", "entry", "wildocc-absent");
    } catch (const Error& e) {
      message = e.what();
    }
    qunsetenv("WILDOCC_PLUGIN_DIR");
    QVERIFY2(message.find("cannot load libwildocc_absent.so, the engine this needs (install the wildocc-absent package") != std::string::npos,
             message.c_str());
    QVERIFY2(message.find(path("plugins").string() + "/libwildocc_absent.so: not there") != std::string::npos, message.c_str());
    QVERIFY2(message.find("/lib/wildocc/libwildocc_absent.so: not there") != std::string::npos, message.c_str());
  }

  void vote_takes_the_majority_and_breaks_ties_by_the_nearest_point() {
    // Around voxel centre (0.1, 0.1, 0.1): one bush (19) nearest, then 3 trees (4), 2 grass (3);
    // the void point (0) never votes.
    const AggregatedCloud cloud = cloud_along_x({{0.11f, 19}, {0.15f, 4}, {0.16f, 4}, {0.17f, 4}, {0.18f, 3}, {0.19f, 3}, {0.12f, 0}});
    const LabelledPoints labelled(cloud, ontology());
    QCOMPARE(labelled.size(), size_t(6));
    const GridSpec g = small_grid();
    std::vector<uint8_t> occupied(g.voxel_count(), 0);
    occupied[g.linear_index(10, 10, 5)] = 1;  // centre (0.1, 0.1, 0.1)
    VoteResult knn = vote_labels(labelled, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Knn, 6);
    QCOMPARE(int(knn.labels[0]), 2);  // tree
    QCOMPARE(knn.confidence[0], 0.5f);
    QVERIFY(std::abs(knn.nearest_distance[0] - 0.01f) < 1e-5f);
    VoteResult nearest = vote_labels(labelled, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Nearest, 6);
    QCOMPARE(int(nearest.labels[0]), 3);  // bush
    // k = 2: bush 1, tree 1 → tie → the bush is nearer.
    VoteResult tie = vote_labels(labelled, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Knn, 2);
    QCOMPARE(int(tie.labels[0]), 3);
  }

  // in_voxel: the points inside the voxel decide when there are at least
  // kInVoxelMinimum of them; denser neighbours outside do not outvote them.
  void in_voxel_vote_lets_the_points_inside_the_voxel_decide() {
    // Voxel x in [0, 0.2]: grass (3) inside at 0.17–0.19, bush (19) outside at 0.21–0.24.
    const AggregatedCloud cloud = cloud_along_x({{0.17f, 3}, {0.18f, 3}, {0.19f, 3}, {0.21f, 19}, {0.22f, 19}, {0.23f, 19}, {0.24f, 19}});
    const GridSpec g = small_grid();
    std::vector<uint8_t> occupied(g.voxel_count(), 0);
    occupied[g.linear_index(10, 10, 5)] = 1;
    {
      const LabelledPoints labelled(cloud, ontology());
      QCOMPARE(int(vote_labels(labelled, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Knn, 7).labels[0]), 3);  // bush 4:3
      const VoteResult in_voxel = vote_labels(labelled, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::InVoxel, 7);
      QCOMPARE(int(in_voxel.labels[0]), 1);  // grass, all three inside
      QCOMPARE(in_voxel.confidence[0], 1.0f);
      QVERIFY(std::abs(in_voxel.nearest_distance[0] - 0.07f) < 1e-5f);
    }
    // Two inside are too few: the plain vote over all six.
    const LabelledPoints fewer(cloud_along_x({{0.18f, 3}, {0.19f, 3}, {0.21f, 19}, {0.22f, 19}, {0.23f, 19}, {0.24f, 19}}), ontology());
    QCOMPARE(int(vote_labels(fewer, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::InVoxel, 6).labels[0]), 3);
    QCOMPARE(vote_name(parse_vote("in_voxel")), std::string("in_voxel"));
  }

  void aggregation_drops_dynamic_classes_the_robot_and_duplicates() {
    const fs::path root = path("agg");
    SequenceWriter writer(root);
    std::vector<LidarPoint> records = {{5, 0, -1, 0.01f},  {5.01f, 0.001f, -1, 0.01f}, {6, 1, -1, 0.01f},
                                       {1, 1, 0.5f, 0.01f}, {-7, 2, 0, 0.01f},        {0, 0, 0, 0}};
    std::vector<uint16_t> labels = {3, 3, 17, 4, 19, 0};  // grass, grass (duplicate), person, robot, bush, zero
    writer.write_scan(0, records, labels);
    writer.write_poses({Eigen::Isometry3d::Identity()});
    GtConfig c;
    c.grid = GridSpec::from_range({-10, -10, -3, 10, 10, 3}, 0.2);
    const Sequence seq = Sequence::open(root);
    const AggregatedCloud cloud = aggregate_window(seq, 0, 1, c, quiet_);
    QCOMPARE(cloud.raw_points, size_t(5));
    QCOMPARE(cloud.size(), size_t(2));  // one grass (thinned), one bush
    QCOMPARE(cloud.labels, (std::vector<uint16_t>{3, 19}));
    QCOMPARE(cloud.ground, (std::vector<uint8_t>{1, 0}));
    WILDOCC_EXPECT_DATA_ERROR(aggregate_window(seq, 1, 1, c, quiet_), "empty window");
    c.grid = GridSpec::from_range({100, 100, 0, 110, 110, 2}, 0.2);
    WILDOCC_EXPECT_DATA_ERROR(aggregate_window(seq, 0, 1, c, quiet_), "falls inside their grids");
  }

  void poisson_with_distance_trim_stays_on_the_surface() {
    std::vector<Eigen::Vector3f> points, origins;
    plane_and_ball(points, origins);
    PoissonSettings s;
    s.depth = 8;
    s.trim_distance = 0.1;
    const SurfaceResult r = reconstruct_surface(points, origins, s, "test");
    QVERIFY(r.mesh.faces.size() > 1000);
    QVERIFY(r.mesh.faces.size() < r.faces_untrimmed);
    size_t far = 0;
    for (const auto& v : r.mesh.vertices) {
      const Eigen::Vector3f p(v[0], v[1], v[2]);
      const float to_plane = std::abs(p.z()), to_ball = std::abs((p - Eigen::Vector3f(0, 0, 0.8f)).norm() - 0.5f);
      far += std::min(to_plane, to_ball) > 0.1f;
    }
    qInfo("%zu of %zu trimmed-mesh vertices farther than 0.1 m from the true surface", far, r.mesh.vertices.size());
    QVERIFY(far < r.mesh.vertices.size() / 100);
    s.memory_cap_bytes = 1e6;
    bool refused = false;
    try {
      reconstruct_surface(points, origins, s, "capped");
    } catch (const Error& e) {
      refused = std::string(e.what()).find("above the memory cap") != std::string::npos;
    }
    QVERIFY(refused);
  }

  // Resolution by size: the depth is the smallest whose finest cell is at
  // most the asked size over the points' extent, and the mesh is built at it.
  void poisson_depth_follows_the_extent_for_a_cell_size() {
    std::vector<Eigen::Vector3f> line;
    for (int n = 0; n <= 100; ++n) line.emplace_back(float(n), 0.f, 0.f);  // 100 m
    QCOMPARE(depth_for_cell(line, 0.15), 10);  // 110 m / 2^10 = 0.107 m; 2^9: 0.215 m
    QVERIFY(cell_of_depth(line, 10) <= 0.15 && cell_of_depth(line, 9) > 0.15);
    line.resize(21);                            // 20 m: the same cell needs fewer levels
    QCOMPARE(depth_for_cell(line, 0.15), 8);
    QVERIFY_EXCEPTION_THROWN(depth_for_cell(line, 0), Error);
    std::vector<Eigen::Vector3f> points, origins;
    plane_and_ball(points, origins);
    PoissonSettings s;
    s.finest_cell = 0.01;  // 3.3 m / 2^9: 0.0064 m (the default depth 8 gives 0.013 m)
    const SurfaceResult r = reconstruct_surface(points, origins, s, "test");
    QCOMPARE(r.depth, 9);
    QVERIFY(r.cell <= 0.01);
    // A depth-only config keeps its hash; a cell size is a new config.
    GtConfig c = GtConfig::paper_depths();
    const std::string before = c.hash(ontology());
    c.cell_ground = 0.15;
    QVERIFY(c.hash(ontology()) != before);
    c.cell_ground = 0;
    QCOMPARE(c.hash(ontology()), before);
    c.cell_non_ground = -1;
    QVERIFY_EXCEPTION_THROWN(c.check(), Error);
  }

  // One world-frame reconstruction per window agrees with reconstructing the
  // same points in the scan's own frame: measured occupancy IoU 0.877 (depth 8,
  // 6 scans); Poisson's octree is not invariant to the frame, so not 1.
  void window_reconstruction_agrees_with_a_per_scan_one() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = fast_config();
    const AggregatedCloud cloud = aggregate_window(seq, 0, seq.size(), c, quiet_);
    PoissonSettings s{8, c.normal_k, "distance", 0.15, 0.1, 0};
    std::vector<Eigen::Vector3f> origins;
    for (size_t i = 0; i < cloud.size(); ++i) origins.push_back(cloud.sensor_origin(i));
    const MeshIndex world(reconstruct_surface(cloud.points, origins, s, "world").mesh);
    const size_t scan = 3;
    const Eigen::Isometry3d world_from_ego = seq.poses()[scan] * c.grid.sensor_to_ego.inverse();
    const Eigen::Isometry3f ego_from_world = world_from_ego.inverse().cast<float>();
    std::vector<Eigen::Vector3f> local_points, local_origins;
    for (size_t i = 0; i < cloud.size(); ++i) {
      local_points.push_back(ego_from_world * cloud.points[i]);
      local_origins.push_back(ego_from_world * origins[i]);
    }
    const MeshIndex local(reconstruct_surface(local_points, local_origins, s, "scan").mesh);
    std::vector<uint8_t> from_window, from_scan;
    voxelize_mesh(world, world_from_ego.inverse(), c.grid, VoxelizeMode::Faces, from_window);
    voxelize_mesh(local, Eigen::Isometry3d::Identity(), c.grid, VoxelizeMode::Faces, from_scan);
    const double agreement = iou(from_window, from_scan);
    qInfo("occupancy IoU, window reconstruction vs per-scan reconstruction: %.4f", agreement);
    QVERIFY(agreement > 0.85);
  }

  // Tiles (issue 14): the window's points cut into XY tiles, each with a
  // margin of its neighbours' points, give the surface one mesh gives at the
  // same finest cell — every face kept by exactly one tile, none lost at the seams.
  void tiled_reconstruction_covers_what_one_mesh_covers() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = fast_config();
    const AggregatedCloud cloud = aggregate_window(seq, 0, seq.size(), c, quiet_);
    std::vector<Eigen::Vector3f> origins;
    for (size_t i = 0; i < cloud.size(); ++i) origins.push_back(cloud.sensor_origin(i));
    PoissonSettings s{8, c.normal_k, "distance", 0.15, 0.1, 0};
    s.finest_cell = 0.2;
    const SurfaceResult whole = reconstruct_tiled(cloud.points, origins, s, "whole");  // tile 0: one mesh
    QCOMPARE(whole.tiles, size_t(1));
    s.tile = 12;
    s.tile_margin = 3;
    const SurfaceResult tiled = reconstruct_tiled(cloud.points, origins, s, "tiled");
    qInfo("%zu tiles, depth %d (cell %.3f m) against one mesh at depth %d (cell %.3f m); %zu / %zu faces", tiled.tiles,
          tiled.depth, tiled.cell, whole.depth, whole.cell, tiled.mesh.faces.size(), whole.mesh.faces.size());
    QVERIFY(tiled.tiles >= 4);
    QVERIFY(tiled.depth < whole.depth);  // a tile needs fewer levels for the same cell
    QVERIFY(tiled.cell <= 0.2);
    QCOMPARE(tiled.points_in_empty_tiles, size_t(0));
    std::vector<uint8_t> from_whole, from_tiles;
    const Eigen::Isometry3d world_from_ego = seq.poses()[3] * c.grid.sensor_to_ego.inverse();
    voxelize_mesh(MeshIndex(whole.mesh), world_from_ego.inverse(), c.grid, VoxelizeMode::Faces, from_whole);
    voxelize_mesh(MeshIndex(tiled.mesh), world_from_ego.inverse(), c.grid, VoxelizeMode::Faces, from_tiles);
    const double agreement = iou(from_whole, from_tiles);
    qInfo("occupancy IoU, tiled vs one mesh: %.4f", agreement);
    QVERIFY(agreement > 0.85);
    // No face is kept by two tiles: the tiled surface has the one mesh's area,
    // not the margins' overlap on top (every face kept gives 1.5x here).
    const double area_ratio = surface_area(tiled.mesh) / surface_area(whole.mesh);
    qInfo("surface area, tiled / one mesh: %.3f", area_ratio);
    QVERIFY(area_ratio > 0.9 && area_ratio < 1.1);
    // The tiles' solves in child processes, beside a second mesh's: the
    // meshes each gives alone in this process, to the byte.
    PoissonSettings whole_settings = s;
    whole_settings.tile = 0;
    const std::vector<SurfaceResult> together = reconstruct_surfaces(
        {SurfaceJob{cloud.points, origins, whole_settings, "whole"}, SurfaceJob{cloud.points, origins, s, "tiled"}}, 2);
    QCOMPARE(together.size(), size_t(2));
    QCOMPARE(together[1].tiles, tiled.tiles);
    QVERIFY(together[0].mesh.vertices == whole.mesh.vertices && together[0].mesh.faces == whole.mesh.faces);
    QVERIFY(together[1].mesh.vertices == tiled.mesh.vertices && together[1].mesh.faces == tiled.mesh.faces);
    GtConfig t;
    const std::string before = t.hash(ontology());
    t.tile = 40;
    QVERIFY(t.hash(ontology()) != before);
    t.tile = 0;
    t.tile_non_ground = 40;
    QVERIFY(t.hash(ontology()) != before);
    t.tile_non_ground = 0.5;
    QVERIFY_EXCEPTION_THROWN(t.check(), Error);
    t.tile_non_ground = 0;
    t.tile = 0.5;
    QVERIFY_EXCEPTION_THROWN(t.check(), Error);
  }

  void the_shipped_config_files_hold_the_defaults_and_the_paper_depths() {
    const GtConfig shipped = GtConfig::from_yaml_file(WILDOCC_RESOURCE_DIR "/configs/generate.yaml");
    QCOMPARE(shipped.to_json(), GtConfig{}.to_json());
    const GtConfig paper = GtConfig::from_yaml_file(WILDOCC_RESOURCE_DIR "/configs/generate-paper-depths.yaml");
    QCOMPARE(paper.to_json(), GtConfig::paper_depths().to_json());
    QVERIFY(paper.hash(ontology()) != shipped.hash(ontology()));
    // A depth named without its cell is the depth used; the other mesh keeps its cell.
    const fs::path depth_only = path("depth-only.yaml");
    test::write_bytes(depth_only, "depth_non_ground: 9\n");
    const GtConfig named = GtConfig::from_yaml_file(depth_only);
    QCOMPARE(named.cell_non_ground, 0.0);
    QCOMPARE(named.cell_own_mesh, 0.0);  // the own meshes are non-ground meshes
    QCOMPARE(named.depth_non_ground, 9);
    QCOMPARE(named.cell_ground, GtConfig{}.cell_ground);
    test::write_bytes(depth_only, "depth_non_ground: 9\ncell_non_ground: 0.1\n");
    QCOMPARE(GtConfig::from_yaml_file(depth_only).cell_non_ground, 0.1);
  }

  // Same inputs and config, byte-identical outputs whatever the thread count
  // (Poisson on one thread: with Open3D's default every core, the meshes —
  // and so the grids — changed from run to run).
  void generate_writes_the_same_bytes_on_one_thread_and_on_all() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = fast_config();
    c.occupy_points = "non_ground";
    const auto run = [&](const GtConfig& config, int threads, const fs::path& out) {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
      generate_ground_truth(seq, out, config, quiet_);
    };
    run(c, 1, path("threads1"));
    const int all = std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
    run(c, all, path("threads_all"));
    run(c, all, path("threads_all_again"));
    // Non-ground tiles: their solves spread over child processes at once.
    GtConfig tiled = c;
    tiled.tile_non_ground = 12;
    run(tiled, 1, path("tiles_threads1"));
    run(tiled, all, path("tiles_threads_all"));
    size_t compared = 0;
    bool tiles_changed_something = false;
    for (uint32_t frame = 0; frame < seq.size(); ++frame)
      for (const std::string& name : {layout::frame_name(frame) + ".npy", layout::frame_name(frame) + "_vote.npz",
                                      layout::frame_name(frame) + "_masks.npz"}) {
        const std::string one = read_file(path("threads1") / name);
        QVERIFY2(one == read_file(path("threads_all") / name), name.c_str());
        QVERIFY2(one == read_file(path("threads_all_again") / name), name.c_str());
        const std::string tiles_one = read_file(path("tiles_threads1") / name);
        QVERIFY2(tiles_one == read_file(path("tiles_threads_all") / name), ("tiles: " + name).c_str());
        tiles_changed_something |= tiles_one != one;
        ++compared;
      }
    QCOMPARE(compared, 3 * seq.size());
    QVERIFY(tiles_changed_something);  // the tiled run did reconstruct differently
  }

  // Reading the next window while this one is reconstructed (issue 16)
  // changes no byte: two windows in one run = each window run alone.
  void reading_the_next_window_ahead_changes_no_byte() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = cheap_config();
    c.window = 3;
    const GenerateReport both = generate_ground_truth(seq, path("ahead_both"), c, quiet_);
    QCOMPARE(both.windows.size(), size_t(2));
    generate_ground_truth(seq, path("ahead_alone"), c, quiet_, size_t{0});
    generate_ground_truth(seq, path("ahead_alone"), c, quiet_, size_t{3});
    for (uint32_t frame = 0; frame < seq.size(); ++frame) {
      const std::string name = layout::frame_name(frame) + ".npy";
      QVERIFY2(read_file(path("ahead_both") / name) == read_file(path("ahead_alone") / name), name.c_str());
    }
  }

  // surface_thin_*: Poisson gets one point per cell (the first in the window's
  // order); the vote and occupy_points keep every aggregated point.
  void surface_thinning_gives_poisson_one_point_per_cell() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = cheap_config();
    c.surface_thin_non_ground = 0.15;
    const AggregatedCloud cloud = aggregate_window(seq, 0, seq.size(), c, quiet_);
    std::set<std::array<int64_t, 3>> cells;
    size_t non_ground = 0;
    for (size_t i = 0; i < cloud.size(); ++i)
      if (!cloud.ground[i]) {
        ++non_ground;
        const Eigen::Vector3f& p = cloud.points[i];
        cells.insert({static_cast<int64_t>(std::floor(p.x() / 0.15f)), static_cast<int64_t>(std::floor(p.y() / 0.15f)),
                      static_cast<int64_t>(std::floor(p.z() / 0.15f))});
      }
    const GenerateReport thinned = generate_ground_truth(seq, path("surface_thin"), c, quiet_);
    const WindowReport& w = thinned.windows.at(0);
    QCOMPARE(w.non_ground_points, non_ground);
    QCOMPARE(w.surface_points.at("non_ground"), cells.size());
    QVERIFY(cells.size() < non_ground / 2);
    QCOMPARE(w.surface_points.at("ground"), w.ground_points);  // surface_thin_ground 0: all of them
    // Every voxel holding a window point is still occupied (occupy_points: all).
    const Eigen::Isometry3d ego_from_world = (seq.poses()[2] * c.grid.sensor_to_ego.inverse()).inverse();
    const OccupancyGrid grid = read_occupancy(path("surface_thin") / "000002.npy", OccupancyFormat::WildOcc, c.grid, ontology());
    for (size_t i = 0; i < cloud.size(); i += 97)
      if (const auto v = c.grid.voxel_of(ego_from_world * cloud.points[i].cast<double>()))
        QVERIFY(grid.at((*v)[0], (*v)[1], (*v)[2]) != kEmpty);
    GtConfig bad = c;
    bad.surface_thin_non_ground = 0.001;
    QVERIFY_EXCEPTION_THROWN(bad.check(), Error);
  }

  void generate_is_resumable_and_scores_well_against_the_truth() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = fast_config();
    c.save_intermediate = true;
    const fs::path out = path("gt");
    const GenerateReport first = generate_ground_truth(seq, out, c, quiet_);
    QCOMPARE(first.scans_written, size_t(6));
    const fs::path intermediate = out / "intermediate" / "window_000000";
    for (const char* file : {"aggregated.ply", "ground_mesh.ply", "non_ground_mesh.ply"}) QVERIFY2(fs::exists(intermediate / file), file);
    QVERIFY(read_mesh(intermediate / "ground_mesh.ply").faces.size() > 1000);
    QCOMPARE(read_point_cloud(intermediate / "aggregated.ply").size(), aggregate_window(seq, 0, 6, c, quiet_).size());
    QVERIFY(fs::exists(out / "000005.npy") && fs::exists(out / "000005_vote.npz") && fs::exists(out / "manifest.json"));
    const auto side = read_npz(out / "000005_vote.npz");
    const OccupancyGrid grid = read_occupancy(out / "000005.npy", OccupancyFormat::WildOcc, c.grid, ontology());
    QCOMPARE(side.at("confidence").element_count(), grid.occupied_count());
    const GenerateReport again = generate_ground_truth(seq, out, c, quiet_);
    QCOMPARE(again.scans_written, size_t(0));
    QCOMPARE(again.scans_skipped, size_t(6));
    EvalOptions o;
    o.mask = "mask_lidar_hits";  // the voxels holding a return, as the accuracy tables score
    const EvalResult r = evaluate_folders(seq_ / "wildocc_truth", out, o, ontology(), quiet_);
    qInfo("6-scan plot, depth 7/8: geometry IoU %.3f, mIoU %.3f on observed voxels", r.matrix.geometry_iou(),
          r.matrix.miou(ontology().evaluated_ids()));
    QCOMPARE(r.scans, size_t(6));
    QVERIFY(r.matrix.geometry_iou() > 0.8);
    QVERIFY(r.matrix.miou(ontology().evaluated_ids()) > 0.6);
    o.split = seq_.parent_path() / "pt_train.lst";  // 6 scans: 4 train, 1 val, 1 test
    const EvalResult split = evaluate_folders(seq_ / "wildocc_truth", out, o, ontology(), quiet_);
    QCOMPARE(split.scans, size_t(4));
    QVERIFY(split.voxels < r.voxels);  // the split's own sums, not the whole run's
    qInfo("the 4 training scans: geometry IoU %.3f, mIoU %.3f", split.matrix.geometry_iou(),
          split.matrix.miou(ontology().evaluated_ids()));
    QVERIFY(split.matrix.geometry_iou() > 0.8);
    QVERIFY(split.matrix.miou(ontology().evaluated_ids()) > 0.6);
  }

  // Issue 12: run A, then run B stopped after its first window, then B again
  // used to report "0 written" while the second window still held A's labels.
  void a_resumed_run_never_mixes_two_configs() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig a = cheap_config();
    a.window = 3;  // two windows of three scans
    GtConfig b = a;
    b.k = 7;
    const fs::path out = path("mixed");
    QCOMPARE(generate_ground_truth(seq, out, a, quiet_).scans_written, size_t(6));
    const std::string a_second_window = test::read_bytes(out / "000004.npy");
    QCOMPARE(generate_ground_truth(seq, out, b, quiet_, size_t(0)).scans_written, size_t(3));  // B, "interrupted"
    const auto record_of = [&](int frame, const GtConfig& c) {
      const std::string stem = layout::frame_name(static_cast<uint32_t>(frame));
      return read_scan_record(out / (stem + ".npy"), out / (stem + "_vote.npz"), c.hash(ontology()));
    };
    QCOMPARE(int(record_of(4, b).state), int(ScanState::OtherConfig));
    QCOMPARE(record_of(4, b).config_hash, a.hash(ontology()));
    // --no-overwrite: refused before any work, the files as they were.
    WILDOCC_EXPECT_DATA_ERROR(generate_ground_truth(seq, out, b, quiet_, std::nullopt, std::nullopt, OnConfigChange::Refuse),
                              "3 scans were generated with another config");
    QCOMPARE(test::read_bytes(out / "000004.npy"), a_second_window);
    const GenerateReport again = generate_ground_truth(seq, out, b, quiet_);
    QCOMPARE(again.scans_written, size_t(3));
    QCOMPARE(again.scans_skipped, size_t(3));
    QCOMPARE(again.scans_rewritten_other_config, size_t(3));
    for (int frame = 0; frame < 6; ++frame) QCOMPARE(int(record_of(frame, b).state), int(ScanState::Done));
    const auto manifest = nlohmann::json::parse(test::read_bytes(out / "manifest.json"));
    QCOMPARE(manifest.at("windows").size(), size_t(2));
    for (const auto& w : manifest.at("windows")) QCOMPARE(w.at("config_hash").get<std::string>(), b.hash(ontology()));
    // A pair that does not belong together (a crash between the two writes) is redone.
    test::write_bytes(out / "000002.npy", test::read_bytes(out / "000001.npy"));
    QCOMPARE(int(record_of(2, b).state), int(ScanState::Missing));
    QCOMPARE(generate_ground_truth(seq, out, b, quiet_).scans_written, size_t(1));
  }

  void a_second_writer_is_told_who_holds_the_folder() {
    const Sequence seq = Sequence::open(seq_);
    const fs::path out = path("locked");
    fs::create_directories(out);
    const auto other = test::start_lock_holder(out);  // the other writer, a process of its own
    const auto holder = static_cast<pid_t>(other->processId());
    WILDOCC_EXPECT_DATA_ERROR(generate_ground_truth(seq, out, cheap_config(), quiet_),
                              "in use by wildocc generate (pid " + std::to_string(holder) + " on ");
    const auto holder_seen = FolderLock::holder_of(out);
    QVERIFY(holder_seen && holder_seen->pid == holder && !holder_seen->since.empty());
    QVERIFY(!fs::exists(out / "manifest.json"));
    // Killed: its lock file stays, its lock does not; the next writer takes over.
    ::kill(holder, SIGKILL);
    QVERIFY(other->waitForFinished(-1));
    QVERIFY(fs::exists(FolderLock::lock_file(out)));
    QVERIFY(!FolderLock::holder_of(out));
    GtConfig c = cheap_config();
    c.window = 3;
    QCOMPARE(generate_ground_truth(seq, out, c, quiet_, size_t(0)).scans_written, size_t(3));
  }

  void a_full_disk_stops_generate_cleanly_and_the_run_resumes() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = cheap_config();
    c.window = 3;
    GtConfig other = c;
    other.k = 5;
    const fs::path out = path("full");
    generate_ground_truth(seq, out, other, quiet_);
    const std::string before = test::read_bytes(out / "000004.npy");
    qputenv("WILDOCC_FAIL_WRITES", "000004.npy");
    WILDOCC_EXPECT_DATA_ERROR(generate_ground_truth(seq, out, c, quiet_), "No space left on device");
    qunsetenv("WILDOCC_FAIL_WRITES");
    QCOMPARE(test::read_bytes(out / "000004.npy"), before);  // the previous file, whole
    for (const auto& entry : fs::directory_iterator(out))
      QVERIFY2(entry.path().filename().string().find(".tmp-") == std::string::npos, entry.path().c_str());
    // Scans 0-2 (the first window) were written before the fault; of the
    // second window's, which run at once, scans 3 and 5 may have been written
    // before 4 failed (seen both ways): the resumed run writes 4 and whichever
    // of them were not, and skips the rest.
    const GenerateReport resumed = generate_ground_truth(seq, out, c, quiet_);
    QVERIFY2(resumed.scans_written >= 1 && resumed.scans_written <= 3, qPrintable(QString::number(resumed.scans_written)));
    QCOMPARE(resumed.scans_written + resumed.scans_skipped, size_t(6));
    QVERIFY(test::read_bytes(out / "000004.npy") != before);  // now this config's scan
    const GenerateReport again = generate_ground_truth(seq, out, c, quiet_);
    QCOMPARE(again.scans_written, size_t(0));
    QCOMPARE(again.scans_skipped, size_t(6));
  }

  void bad_inputs_give_clear_messages() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = fast_config();
    c.ground_classes = {"asphalt"};
    bool no_ground = false;
    try {
      generate_ground_truth(seq, path("noground"), c, quiet_);
    } catch (const Error& e) {
      no_ground = std::string(e.what()).find("no ground points") != std::string::npos;
    }
    QVERIFY(no_ground);
    c = fast_config();
    c.grid = GridSpec::from_range({200, 200, 0, 220, 220, 8}, 0.2);
    WILDOCC_EXPECT_DATA_ERROR(generate_ground_truth(seq, path("miss"), c, quiet_), "falls inside their grids");
    EvalOptions o;
    WILDOCC_EXPECT_DATA_ERROR(evaluate_folders(path("nowhere"), path("gt"), o, ontology(), quiet_), "folder does not exist");
    test::write_bytes(path("lonely/000099.npy"), test::read_bytes(path("gt/000001.npy")));
    WILDOCC_EXPECT_DATA_ERROR(evaluate_folders(seq_ / "wildocc_truth", path("lonely"), o, ontology(), quiet_),
                              "no truth grid with stem 000099");
    o.grid = GridSpec::from_range({0, -10, -2, 20, 10, 4}, 0.2);
    // Folders that record their grid: a --grid that contradicts it is refused before any file is read.
    WILDOCC_EXPECT_DATA_ERROR(evaluate_folders(seq_ / "wildocc_truth", path("gt"), o, ontology(), quiet_),
                              "but --grid names 100×100×30");
    // Files with no grid.yaml beside them: the file's own shape is checked against the grid.
    for (const char* bare : {"bare_truth", "bare_pred"})
      test::write_bytes(path(bare) / "000001.npz", test::read_bytes(seq_ / "wildocc_truth" / "000001.npz"));
    WILDOCC_EXPECT_DATA_ERROR(evaluate_folders(path("bare_truth"), path("bare_pred"), o, ontology(), quiet_),
                              "shape is (100, 100, 40), the grid is (100, 100, 30)");
  }
};

int main(int argc, char** argv) {
  test::hold_lock_if_asked(argc, argv);
  QCoreApplication app(argc, argv);
  TestPipeline test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_pipeline.moc"
