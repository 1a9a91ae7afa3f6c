#pragma once
// Helpers shared by the test suites: small sequences on disk, raw files,
// and an assertion that a call throws DataError mentioning a text.
#include <QtTest/QtTest>
#include <QProcess>
#include <filesystem>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/rellis/scan.h"

namespace wildocc::test {

// `scans` organized scans of `records` records each (every third a zero
// record), labels cycling through grass/tree/bush, identity-ish poses, the
// RELLIS camera's calibration files.
void write_small_sequence(const std::filesystem::path& root, int scans, int records = 96);
void write_bytes(const std::filesystem::path& file, const std::string& bytes);
std::string read_bytes(const std::filesystem::path& file);
// A small synthetic sequence (the "plot" preset, 1024 columns) in root/00000;
// images of the given size, none when width is 0. Returns the sequence folder.
// `seed`: another world (the preset's seed when not given).
std::filesystem::path synthesize_plot(const std::filesystem::path& root, int scans, int image_width = 0, int image_height = 0,
                                      std::optional<unsigned> seed = std::nullopt);
// A stand-in of the release (synth --layout release): `sequences` sequences of
// `scans` scans at 1024 columns under out/Rellis-3D, extrinsics under
// out/Rellis_3D. Returns out/Rellis-3D.
// A labels folder of the synthetic sequence SEQ's exact truth, in the
// pipeline's format (NNNNNN.npy and grid.yaml): what the studio's tests edit.
std::filesystem::path labels_from_truth(const std::filesystem::path& sequence, const std::filesystem::path& out);
// This process's resident set size (/proc/self/statm), in MB.
double resident_mb();

std::filesystem::path synthesize_release(const std::filesystem::path& out, int sequences, int scans,
                                         int image_width = 96, int image_height = 60);
// A program run to its end as a user runs it: exit code (−2 for a crash) and
// stdout + stderr. `without` names environment variables to remove (e.g.
// DISPLAY, to run with no display).
struct ProcessResult {
  int code;
  QString output;
};
ProcessResult run_process(const QString& program, const QStringList& args, const QStringList& without = {});
// The wildocc CLI (WILDOCC_CLI, set by CTest).
inline ProcessResult run_cli(const QStringList& args) { return run_process(qEnvironmentVariable("WILDOCC_CLI"), args); }

// Another process holding a folder's lock (core/common/folder_lock.h): the
// test binary itself, run as `BINARY --hold-lock DIR`. A test main that calls
// hold_lock_if_asked(argc, argv) first serves it; start_lock_holder returns
// once the lock is held, and the holder keeps it until killed.
void hold_lock_if_asked(int argc, char** argv);
std::unique_ptr<QProcess> start_lock_holder(const std::filesystem::path& dir);

// Path of Debian's python3 with numpy, or empty when absent (a test that needs
// it fails then: python3-numpy is in packaging/debian-packages.txt).
std::string python_with_numpy();

}  // namespace wildocc::test

// Fails unless `expr` throws wildocc::DataError whose message contains `text`.
#define WILDOCC_EXPECT_DATA_ERROR(expr, text)                                                  \
  do {                                                                                         \
    bool thrown_ = false;                                                                      \
    try {                                                                                      \
      (void)(expr);                                                                            \
    } catch (const wildocc::DataError& e_) {                                                   \
      thrown_ = true;                                                                          \
      const std::string what_ = e_.what();                                                     \
      if (what_.find(text) == std::string::npos)                                               \
        QFAIL(("message '" + what_ + "' lacks '" + std::string(text) + "'").c_str());          \
    }                                                                                          \
    if (!thrown_) QFAIL("expected a DataError mentioning '" + QByteArray(std::string(text).c_str()) + "'"); \
  } while (0)
