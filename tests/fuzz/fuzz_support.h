#pragma once
// Shared by the libFuzzer harnesses of tests/fuzz (docs/reliability.md).
//
// Every harness feeds its input to one of wildocc_core's real readers. A
// reader refusing the input with the error it documents (wildocc::Error,
// DataError included) is correct behaviour and is swallowed here; anything
// else — another exception escaping, an ASan/UBSan report, a crash, a hang,
// memory beyond run.sh's limits — is left to libFuzzer to report as a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc::fuzz {

// This process's scratch folder: /dev/shm/wildocc-fuzz-PID (or under $TMPDIR
// when /dev/shm is missing), created on first use, removed at exit.
const std::filesystem::path& scratch();
// A fresh empty folder scratch()/name.
std::filesystem::path fresh_dir(const std::string& name);

// Writes `bytes` to `file` (creating its folder), replacing what was there.
void write_bytes(const std::filesystem::path& file, std::string_view bytes);
// scratch()/name holding the input.
std::filesystem::path write_input(const std::string& name, const uint8_t* data, size_t size);

inline std::string_view as_view(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `read`; the reader's documented refusal (wildocc::Error) ends the input.
template <typename Read>
void refusal_is_fine(Read&& read) {
  try {
    read();
  } catch (const wildocc::Error&) {
  }
}

// Inputs that stand for several files: a byte whose bit n says whether part
// n is present, then each present part as a little-endian uint16 length and
// that many bytes (a length beyond the end takes what is left). make_corpus
// writes seeds with pack_parts.
std::vector<std::optional<std::string>> unpack_parts(std::string_view input, size_t parts);
std::string pack_parts(const std::vector<std::optional<std::string>>& parts);

// The small grid the SemanticKITTI, Occ3D, vote side file and journal
// harnesses read into (10×10×4 voxels of 0.2 m), so that a whole file is a
// few hundred bytes and the fuzzer can reach exact sizes.
GridSpec small_grid();
// The pipeline grid the vote side file harness checks against: small_grid()
// with every voxel whose (i + 2j + 3k) % 5 == 0 labelled 1 (grass).
OccupancyGrid small_generated_grid();
// A minimal RELLIS-3D sequence in scratch()/name: one organized scan of
// `records` records, its labels, poses.txt; returns its folder.
std::filesystem::path minimal_sequence(const std::string& name, uint32_t records = 16);

}  // namespace wildocc::fuzz
