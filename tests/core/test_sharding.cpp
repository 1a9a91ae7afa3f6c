// Sharded generation (generate_shard.h): the parts of a run write the bytes one
// whole run writes, whatever their order and thread count; --merge says what
// is missing and how to redo it; the plan is balanced and the same every time.
#include <QtTest/QtTest>
#include <tbb/global_control.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <thread>
#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/common/thread_budget.h"
#include "core/formats/labels_folder.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/generate_shard.h"
#include "core/rellis/dataset.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
// Every file a run leaves for its users, by name (manifests hold timings, the lock and parts are bookkeeping).
std::map<std::string, std::string> label_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name != "manifest.json") files[name] = test::read_bytes(entry.path());
  }
  return files;
}

ino_t inode_of(const fs::path& file) {
  struct stat st {};
  return ::stat(file.c_str(), &st) == 0 ? st.st_ino : 0;
}

// `TEST --print-temporary-name TARGET`: this process's pid and the temporary
// name write_file_atomically gives TARGET (the test of two processes with one pid).
void print_temporary_name_if_asked(int argc, char** argv) {
  if (argc != 3 || std::string(argv[1]) != "--print-temporary-name") return;
  write_file_atomically(argv[2], [](const fs::path& tmp) {
    std::printf("pid %ld: %s\n", static_cast<long>(::getpid()), tmp.filename().c_str());
    test::write_bytes(tmp, "x");
  });
  std::exit(0);
}

// `wildocc generate` of the test's world with config()'s settings, and more arguments.
QStringList generate_args(const fs::path& seq, const fs::path& out, const QStringList& more) {
  return QStringList{"generate", "-q", QString::fromStdString(seq.string()), "--out", QString::fromStdString(out.string()),
                     "--config", WILDOCC_RESOURCE_DIR "/configs/generate-paper-depths.yaml", "--window", "4",
                     "--depth-ground", "6", "--depth-non-ground", "6"} +
         more;
}

void set_env(const char* name, const char* value) {
  if (value)
    ::setenv(name, value, 1);
  else
    ::unsetenv(name);
}
}  // namespace

class TestSharding : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path seq_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }
  // Three windows of four scans; what is written matters here, not how good it is.
  GtConfig config() {
    GtConfig c = GtConfig::paper_depths();
    c.window = 4;
    c.depth_ground = 6;
    c.depth_non_ground = 6;
    return c;
  }
  DatasetSelection selection() { return select_dataset(seq_.string()); }

 private slots:
  void initTestCase() { seq_ = test::synthesize_plot(path("world"), 12); }

  void shards_write_the_bytes_of_one_whole_run() {
    const GtConfig c = config();
    {
      const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      generate_ground_truth(Sequence::open(seq_, ontology()), path("whole"), c, quiet_);
    }
    const DatasetSelection d = selection();
    // Out of order, each on another thread count.
    for (const auto& [index, threads] : {std::pair<size_t, size_t>{2, 2}, {0, 1}, {1, 2}}) {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      const ShardReport r = generate_shard(d, path("sharded"), c, ontology(), Shard{index, 3}, quiet_,
                                           OnConfigChange::Rewrite, "wildocc generate world --out sharded");
      QCOMPARE(r.windows_planned, size_t{1});
      QCOMPARE(r.scans_written, size_t{4});
    }
    const MergeReport merged = merge_shards(path("sharded"));
    QVERIFY(merged.complete());
    QCOMPARE(merged.scans_done, size_t{12});
    const auto whole = label_files(path("whole")), sharded = label_files(path("sharded"));
    QCOMPARE(whole.size(), size_t{3 * 12 + 1});  // NNNNNN.npy, NNNNNN_masks.npz, NNNNNN_vote.npz, grid.yaml
    QVERIFY(whole == sharded);
    const auto manifest = nlohmann::json::parse(test::read_bytes(path("sharded") / "manifest.json"));
    QCOMPARE(manifest.at("windows").size(), size_t{3});
    QCOMPARE(manifest.at("config_hash").get<std::string>(), c.hash(ontology()));
    QCOMPARE(manifest.at("scans_written").get<size_t>(), size_t{12});
  }

  void merge_lists_what_is_missing_and_the_commands_that_redo_it() {
    const DatasetSelection d = selection();
    generate_shard(d, path("half"), config(), ontology(), Shard{0, 2}, quiet_, OnConfigChange::Rewrite,
                   "wildocc generate world --out half");
    const MergeReport r = merge_shards(path("half"));
    QVERIFY(!r.complete());
    QCOMPARE(r.parts_found, size_t{1});
    QCOMPARE(r.windows, size_t{3});
    QVERIFY(r.windows_complete >= 1 && r.windows_complete < 3);
    QCOMPARE(r.missing.size(), r.windows - r.windows_complete);
    QVERIFY2(r.missing.front().find("never started") != std::string::npos, r.missing.front().c_str());
    QCOMPARE(r.redo_commands, std::vector<std::string>{"wildocc generate world --out half --shard 1/2"});
    QVERIFY(!fs::exists(path("half") / "manifest.json"));  // nothing claims a complete run
    // A scan lost after its part finished is missing again, and named.
    generate_shard(d, path("half"), config(), ontology(), Shard{1, 2}, quiet_, OnConfigChange::Rewrite, "x");
    QVERIFY(merge_shards(path("half")).complete());
    fs::remove(path("half") / "000005.npy");
    const MergeReport lost = merge_shards(path("half"));
    QVERIFY(!lost.complete());
    QCOMPARE(lost.scans_done, size_t{11});
    QVERIFY2(lost.missing.front().find("window 4-7") != std::string::npos, lost.missing.front().c_str());
    QVERIFY2(lost.missing.front().find("finished") != std::string::npos, lost.missing.front().c_str());
  }

  // Each difference alone: a part of another config cut into the same parts
  // (the plan is the same), then a part of this config cut otherwise.
  void parts_of_another_run_are_refused() {
    const DatasetSelection d = selection();
    generate_shard(d, path("mixed"), config(), ontology(), Shard{0, 2}, quiet_, OnConfigChange::Rewrite, "a");
    GtConfig other = config();
    other.k = 7;
    const RunPlan mine = plan_run(d, config(), ontology(), 2), theirs = plan_run(d, other, ontology(), 2);
    QCOMPARE(theirs.windows.size(), mine.windows.size());
    for (size_t w = 0; w < mine.windows.size(); ++w)
      QVERIFY(theirs.windows[w].first == mine.windows[w].first && theirs.windows[w].shard == mine.windows[w].shard);
    generate_shard(d, path("mixed"), other, ontology(), Shard{1, 2}, quiet_, OnConfigChange::Rewrite, "b");
    WILDOCC_EXPECT_DATA_ERROR(merge_shards(path("mixed")), "another run (config " + other.hash(ontology()) + ", 2 parts)");
    generate_shard(d, path("recut"), config(), ontology(), Shard{0, 2}, quiet_, OnConfigChange::Rewrite, "a");
    generate_shard(d, path("recut"), config(), ontology(), Shard{1, 3}, quiet_, OnConfigChange::Rewrite, "b");
    WILDOCC_EXPECT_DATA_ERROR(merge_shards(path("recut")), "another run (config " + config().hash(ontology()) + ", 3 parts)");
    fs::create_directories(path("empty"));
    WILDOCC_EXPECT_DATA_ERROR(merge_shards(path("empty")), "no parts");
  }

  // Fault 13: every part rewrote OUT/grid.yaml. Now the first part writes it
  // and the others leave it (the same file, not a copy renamed over it);
  // one recording another grid is rewritten.
  void grid_yaml_is_written_once_by_the_parts() {
    const DatasetSelection d = selection();
    const fs::path out = path("grid-once");
    generate_shard(d, out, config(), ontology(), Shard{0, 3}, quiet_, OnConfigChange::Rewrite, "a");
    const ino_t first = inode_of(out / kLabelsFolderFile);
    QVERIFY(first != 0);
    generate_shard(d, out, config(), ontology(), Shard{1, 3}, quiet_, OnConfigChange::Rewrite, "a");
    QCOMPARE(inode_of(out / kLabelsFolderFile), first);
    record_labels_folder(out, OccupancyFormat::WildOcc, GridSpec::preset("wildocc-v2"));
    generate_shard(d, out, config(), ontology(), Shard{2, 3}, quiet_, OnConfigChange::Rewrite, "a");
    QVERIFY(read_labels_folder(out).grid->same_geometry(config().grid));
  }

  // Fault 13: temporary names were TARGET.tmp-PID-N, and containers give
  // jobs the same pids: two nodes' parts wrote one temporary file. Two
  // processes here, each pid 1 in a PID namespace of its own, as in containers.
  void two_processes_with_one_pid_pick_different_temporary_names() {
    const QString self = QCoreApplication::applicationFilePath(), target = QString::fromStdString(path("names/grid.yaml").string());
    QStringList names;
    QString why;
    for (const QStringList& unshare : {QStringList{"--pid", "--fork"}, QStringList{"--user", "--map-root-user", "--pid", "--fork"}}) {
      names.clear();
      for (int n = 0; n < 2; ++n) {
        const test::ProcessResult r = test::run_process("unshare", unshare + QStringList{self, "--print-temporary-name", target});
        if (r.code == 0) names << r.output.trimmed();
        else why = r.output;
      }
      if (names.size() == 2) break;
    }
    if (names.size() != 2) QSKIP(qPrintable("no PID namespace can be made here (unshare: " + why.trimmed() + ")"));
    qInfo("%s | %s", qPrintable(names[0]), qPrintable(names[1]));
    QVERIFY2(names[0].startsWith("pid 1: grid.yaml.tmp-") && names[1].startsWith("pid 1: grid.yaml.tmp-"), qPrintable(names.join(" | ")));
    QVERIFY2(names[0] != names[1], qPrintable(names.join(" | ")));
    char host[256] = {};
    QVERIFY(::gethostname(host, sizeof host - 1) == 0);
    QVERIFY2(names[0].contains(QString(".tmp-") + host + "-"), qPrintable(names[0]));
  }

  // Fault 14: the parts above run one after another in one process, where
  // the folder lock is shared anyway. Here three `wildocc generate --shard`
  // processes run at once, then --merge: the bytes of one whole run.
  void concurrent_part_processes_write_the_bytes_of_one_whole_run() {
    const QString cli = qEnvironmentVariable("WILDOCC_CLI");
    QVERIFY2(!cli.isEmpty(), "WILDOCC_CLI is not set");
    const test::ProcessResult whole = test::run_process(cli, generate_args(seq_, path("cli-whole"), {}));
    QVERIFY2(whole.code == 0, qPrintable(whole.output));
    std::vector<std::unique_ptr<QProcess>> parts;
    for (int index = 0; index < 3; ++index) {
      parts.push_back(std::make_unique<QProcess>());
      parts.back()->setProcessChannelMode(QProcess::MergedChannels);
      parts.back()->start(cli, generate_args(seq_, path("cli-parts"), {"--shard", QString("%1/3").arg(index)}));
    }
    for (auto& part : parts) {
      QVERIFY(part->waitForFinished(-1));
      QVERIFY2(part->exitStatus() == QProcess::NormalExit && part->exitCode() == 0, part->readAll().constData());
    }
    const test::ProcessResult merged = test::run_process(cli, {"generate", "--merge", QString::fromStdString(path("cli-parts").string())});
    QVERIFY2(merged.code == 0 && merged.output.contains("3 of 3 windows complete"), qPrintable(merged.output));
    const auto expected = label_files(path("cli-whole")), got = label_files(path("cli-parts"));
    QCOMPARE(expected.size(), size_t{3 * 12 + 1});  // labels, masks and vote side files, grid.yaml
    for (const auto& [name, bytes] : expected) QVERIFY2(got.count(name) && got.at(name) == bytes, name.c_str());
    QCOMPARE(got.size(), expected.size());
  }

  void the_plan_is_balanced_and_the_same_every_time() {
    GtConfig c = config();
    c.window = 2;  // six windows
    const RunPlan plan = plan_run(selection(), c, ontology(), 4);
    QCOMPARE(plan.windows.size(), size_t{6});
    std::vector<size_t> per_shard(4, 0);
    for (const auto& w : plan.windows) {
      QVERIFY(w.shard < 4);
      ++per_shard[w.shard];
      QCOMPARE(w.frames.size(), size_t{2});
      QCOMPARE(w.raw_points, 2.0 * 1024 * 64);  // 1024 columns x 64 beams, from the files' sizes
      QVERIFY(w.seconds > 0 && w.memory_gb > 0);
    }
    QCOMPARE(per_shard, (std::vector<size_t>{2, 2, 1, 1}));
    double longest = 0, shortest = 1e9;
    for (size_t s = 0; s < 4; ++s) {
      longest = std::max(longest, plan.shard_seconds(s));
      shortest = std::min(shortest, plan.shard_seconds(s));
    }
    QVERIFY(longest - shortest <= plan.windows.front().seconds + 1e-9);
    const RunPlan again = plan_run(selection(), c, ontology(), 4);
    for (size_t w = 0; w < plan.windows.size(); ++w) QCOMPARE(again.windows[w].shard, plan.windows[w].shard);
    // A split leaves out the windows with no scan of it.
    test::write_bytes(path("world") / "pt_two.lst", "00000/os1_cloud_node_kitti_bin/000003.bin 00000/os1_cloud_node_semantickitti_label_id/000003.label\n");
    const RunPlan split = plan_run(select_dataset(path("world").string() + "@pt_two.lst"), c, ontology(), 2);
    QCOMPARE(split.windows.size(), size_t{1});
    QCOMPARE(split.windows.front().first, size_t{2});
    QCOMPARE(split.windows.front().frames, std::vector<uint32_t>{3});
  }

  void shard_text_and_the_slurm_environment() {
    QCOMPARE(parse_shard("2/4").index, size_t{2});
    QCOMPARE(parse_shard("2/4").name(), std::string("part-0002-of-0004"));
    for (const char* bad : {"4/4", "1", "a/4", "1/0", "-1/4", "1/4x", ""}) QVERIFY_EXCEPTION_THROWN(parse_shard(bad), Error);
    set_env("SLURM_ARRAY_TASK_ID", nullptr);
    QVERIFY(!shard_from_environment());
    set_env("SLURM_ARRAY_TASK_ID", "5");
    set_env("SLURM_ARRAY_TASK_COUNT", "4");
    set_env("SLURM_ARRAY_TASK_MIN", "3");
    const auto shard = shard_from_environment();
    QVERIFY(shard && shard->index == 2 && shard->count == 4);
    set_env("SLURM_ARRAY_TASK_ID", "9");
    QVERIFY_EXCEPTION_THROWN(shard_from_environment(), Error);
    set_env("SLURM_ARRAY_TASK_ID", nullptr);
    set_env("SLURM_ARRAY_TASK_COUNT", nullptr);
    set_env("SLURM_ARRAY_TASK_MIN", nullptr);
  }

  void the_thread_budget_follows_the_flag_then_slurm_then_the_cores() {
    set_env("SLURM_CPUS_PER_TASK", "3");
    QCOMPARE(resolve_thread_budget(5), 5);
    QCOMPARE(resolve_thread_budget(), 3);
    set_env("SLURM_CPUS_PER_TASK", "lots");
    QVERIFY_EXCEPTION_THROWN(resolve_thread_budget(), Error);
    set_env("SLURM_CPUS_PER_TASK", nullptr);
    QCOMPARE(resolve_thread_budget(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    apply_thread_budget(1);
    QCOMPARE(thread_budget(), 1);
    QCOMPARE(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism), size_t{1});
    apply_thread_budget(2);
    QCOMPARE(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism), size_t{2});
    QVERIFY_EXCEPTION_THROWN(apply_thread_budget(0), Error);
  }
};

int main(int argc, char** argv) {
  print_temporary_name_if_asked(argc, argv);
  QCoreApplication app(argc, argv);
  TestSharding test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_sharding.moc"
