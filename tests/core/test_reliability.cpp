// Issue 12: inputs that lie about their size, absurd grids, one writer per
// folder, and writes that fail as a full disk does. Each case here crashed,
// allocated without bound or reported without the file's name before.
#include <QtTest/QtTest>

#include "core/common/atomic_file.h"
#include "core/common/folder_lock.h"
#include "core/editing/edit_history.h"
#include "core/editing/edited_labels.h"
#include "core/formats/labels_folder.h"
#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
// A version 1.0 .npy of `header` (the dict text) followed by `data`.
std::string npy_with_header(const std::string& header, const std::string& data) {
  std::string dict = header;
  dict.append((64 - (10 + dict.size() + 1) % 64) % 64, ' ');
  dict += '\n';
  std::string out = "\x93NUMPY\x01";
  out += '\0';
  out += static_cast<char>(dict.size() & 0xFF);
  out += static_cast<char>(dict.size() >> 8);
  return out + dict + data;
}

// Rewrites the uncompressed size of every member in a zip's local and
// central headers (a member that claims more than it holds).
void claim_member_size(std::string& zip, uint32_t size) {
  for (size_t at = 0; (at = zip.find("PK\x03\x04", at)) != std::string::npos; at += 4) std::memcpy(&zip[at + 22], &size, 4);
  for (size_t at = 0; (at = zip.find("PK\x01\x02", at)) != std::string::npos; at += 4) std::memcpy(&zip[at + 24], &size, 4);
}

// One saved step on scan 3: voxel `index` painted from empty to grass.
EditHistory one_step_history(uint32_t index) {
  EditHistory history;
  history.saved_hash[3] = 0x0123'4567'89ab'cdefull;
  EditStep::Part part{3, VoxelEdit{}, {0}, {1}};
  part.edit.changes = {VoxelChange{index, 0, 1}};
  history.steps.push_back({"paint", {part}});
  return history;
}

// The one change a history of one_step_history holds.
std::vector<VoxelChange> changes_of(const EditHistory& history) {
  if (history.steps.size() != 1 || history.steps[0].parts.size() != 1) return {};
  return history.steps[0].parts[0].edit.changes;
}
}  // namespace

class TestReliability : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }

 private slots:
  void an_npy_shape_that_overflows_is_refused() {
    // (2^61 + 1) × 4 × 8 bytes wraps to 32: the 32 bytes of data used to pass the size check.
    test::write_bytes(path("wrap.npy"),
                      npy_with_header("{'descr': '<i8', 'fortran_order': False, 'shape': (2305843009213693953, 4), }",
                                      std::string(32, '\0')));
    WILDOCC_EXPECT_DATA_ERROR(read_npy(path("wrap.npy")), "wrap.npy: shape (2305843009213693953, 4) of <i8 overflows");
  }

  void a_bad_number_in_an_npy_header_names_the_file() {
    test::write_bytes(path("digits.npy"),
                      npy_with_header("{'descr': '<i8', 'fortran_order': False, 'shape': (99999999999999999999999, 4), }", ""));
    WILDOCC_EXPECT_DATA_ERROR(read_npy(path("digits.npy")), "digits.npy: npy header: bad shape");
    test::write_bytes(path("dtype.npy"), npy_with_header("{'descr': '<ix', 'fortran_order': False, 'shape': (1,), }", "x"));
    WILDOCC_EXPECT_DATA_ERROR(read_npy(path("dtype.npy")), "dtype.npy: dtype '<ix' is not a plain numeric type");
  }

  void an_npz_member_claiming_more_than_it_holds_is_refused() {
    write_npz(path("small.npz"), {{"a", make_npy("<f4", {4}, std::vector<float>{1, 2, 3, 4})}});
    std::string zip = test::read_bytes(path("small.npz"));
    claim_member_size(zip, 0xF0000000u);  // 3.75 GiB declared, 144 bytes inside
    test::write_bytes(path("liar.npz"), zip);
    WILDOCC_EXPECT_DATA_ERROR(read_npz(path("liar.npz")), "liar.npz: member a.npy is shorter than it declares");
  }

  void an_absurd_grid_is_refused_before_allocation() {
    test::write_bytes(path("tiny/grid.yaml"), "grid:\n  range: [0, -10, -2, 20, 10, 4]\n  voxel_size: 0.0005\n");
    WILDOCC_EXPECT_DATA_ERROR(GridSpec::from_yaml_file(path("tiny/grid.yaml")), "more than the 2^30 a grid may hold");
    WILDOCC_EXPECT_DATA_ERROR(read_labels_folder(path("tiny")), "more than the 2^30");
    test::write_bytes(path("inf/grid.yaml"), "grid:\n  range: [0, -10, -2, .inf, 10, 4]\n  voxel_size: 0.2\n");
    WILDOCC_EXPECT_DATA_ERROR(GridSpec::from_yaml_file(path("inf/grid.yaml")), "six finite numbers");
    bool refused = false;
    try {
      OccupancyGrid({65536, 65536, 2});
    } catch (const Error& e) {
      refused = std::string(e.what()).find("2^30") != std::string::npos;
    }
    QVERIFY(refused);
    static_assert(kMaxGridVoxels <= size_t(UINT32_MAX) + 1, "edits store voxel indices as uint32");
  }

  void a_folder_lock_is_shared_within_a_process_and_released_with_it() {
    const fs::path dir = path("locked");
    {
      const FolderLock first = FolderLock::acquire(dir, "test");
      const FolderLock second = FolderLock::acquire(dir, "test");  // the studio running the pipeline into its folder
      const auto holder = FolderLock::holder_of(dir);
      QVERIFY(holder && holder->pid == static_cast<long>(QCoreApplication::applicationPid()) && holder->program == "test");
    }
    QVERIFY(!FolderLock::holder_of(dir));
    test::write_bytes(dir / "read-only-parent", "");
    WILDOCC_EXPECT_DATA_ERROR(FolderLock::acquire(dir / "read-only-parent", "test"), "read-only-parent");
  }

  void a_failed_write_leaves_the_previous_file_and_no_temporary() {
    const fs::path file = path("faults/grid.npy");
    write_file_atomically(file, std::string("previous"));
    qputenv("WILDOCC_FAIL_WRITES", "grid.npy");
    WILDOCC_EXPECT_DATA_ERROR(write_file_atomically(file, std::string("next")), "No space left on device");
    WILDOCC_EXPECT_DATA_ERROR(write_npy(file, make_npy("|u1", {1}, std::vector<uint8_t>{1})), "No space left on device");
    qunsetenv("WILDOCC_FAIL_WRITES");
    QCOMPARE(test::read_bytes(file), std::string("previous"));
    size_t entries = 0;
    for (const auto& entry : fs::directory_iterator(file.parent_path())) entries += entry.is_regular_file();
    QCOMPARE(entries, size_t(1));
    write_file_atomically(file, std::string("next"));  // the fault gone, the same write succeeds
    QCOMPARE(test::read_bytes(file), std::string("next"));
  }

  // Issue 34, fault 11: a damaged history.bin was read as it came, and the
  // first undo wrote at whatever voxel index the damage made.
  void a_flipped_byte_in_an_edit_history_is_refused_by_its_checksum() {
    const fs::path file = path("history/.wildocc/history.bin");
    write_edit_history(file, one_step_history(0x2a));
    QCOMPARE(changes_of(read_edit_history(file)), changes_of(one_step_history(0x2a)));
    std::string bytes = test::read_bytes(file);
    const size_t at = bytes.find(std::string("\x2a\0\0\0\0\x01", 6));  // the change: index, before, after
    QVERIFY(at != std::string::npos);
    bytes[at + 3] = '\x7f';  // index 0x7f00002a: far outside any grid
    test::write_bytes(file, bytes);
    WILDOCC_EXPECT_DATA_ERROR(read_edit_history(file), "history.bin: edit history checksum does not match");
    WILDOCC_EXPECT_DATA_ERROR(read_edit_history(file, 1000), "checksum does not match");
  }

  void an_edit_history_voxel_outside_the_grid_is_refused() {
    const fs::path file = path("outside/.wildocc/history.bin");
    write_edit_history(file, one_step_history(1000));  // a good checksum over a bad index
    QCOMPARE(changes_of(read_edit_history(file, 1001)), changes_of(one_step_history(1000)));
    WILDOCC_EXPECT_DATA_ERROR(read_edit_history(file, 1000),
                              "corrupt edit history (voxel 1000 of scan 3 is outside a grid of 1000 voxels)");
  }

  // Version 1 had no checksum: refused with its own message (edit_history.h says why).
  void a_version_1_edit_history_is_refused_with_its_own_message() {
    const fs::path file = path("v1/.wildocc/history.bin");
    write_edit_history(file, one_step_history(7));
    std::string bytes = test::read_bytes(file);
    bytes.resize(bytes.size() - 8);               // no checksum...
    bytes.replace(0, 18, "WILDOCC-HISTORY-1\n");  // ...under the old magic
    test::write_bytes(file, bytes);
    WILDOCC_EXPECT_DATA_ERROR(read_edit_history(file, 100), "an edit history of version 1 (no checksum) is not read");
  }
};

QTEST_GUILESS_MAIN(TestReliability)
#include "test_reliability.moc"
