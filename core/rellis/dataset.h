#pragma once
// What a user names on the command line or in the studio: one RELLIS-3D
// sequence folder or a dataset root (a folder of sequence folders, as the
// release's zips unpack), optionally restricted to a split list:
//   Rellis-3D               every sequence of the root
//   Rellis-3D/00000         one sequence
//   Rellis-3D@pt_test.lst   the frames pt_test.lst names (a file in the root)
//   Rellis-3D@test          the same; SEQ@split takes the list beside SEQ
//   Rellis-3D@/x/my.lst     a split list anywhere
// Split lines are "SEQ/os1_cloud_node_kitti_bin/NNNNNN.bin SEQ/…label/NNNNNN.label"
// relative to the root; the last line may lack its newline.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/rellis/sequence.h"

namespace wildocc {

bool is_sequence_folder(const std::filesystem::path& dir);  // holds os1_cloud_node_kitti_bin/
// The sequence folders of a dataset root, by name.
std::vector<std::filesystem::path> sequence_folders(const std::filesystem::path& root);

// sequence name → frames. Throws DataError naming the file and line for a
// malformed line.
using SplitFrames = std::map<std::string, std::set<uint32_t>>;
SplitFrames read_split_list(const std::filesystem::path& file);

struct SequenceSelection {
  std::filesystem::path folder;
  std::string name;
  std::optional<std::set<uint32_t>> frames;  // empty: every scan
  bool selected(uint32_t frame) const { return !frames || frames->count(frame) > 0; }
};

struct DatasetSelection {
  std::string text;             // as the user wrote it
  std::filesystem::path root;   // the dataset root (a sequence's parent)
  bool whole_root = false;      // the user named the root, not a sequence
  std::optional<std::filesystem::path> split_file;
  std::vector<SequenceSelection> sequences;
  SequenceOpenOptions open_options;  // where else calibration is looked for

  Sequence open(size_t i, const Ontology& ontology) const;
  // The scans of sequence i the selection takes (all, or the split's).
  // Throws DataError naming the split list when it names a frame the
  // sequence has no scan of.
  std::vector<size_t> scans_of(size_t i, const Sequence& sequence) const;
};

// Throws DataError for a path that is neither a sequence nor a root of
// sequences, a missing or malformed split list, a split naming no scan of the
// selection, or one naming a sequence the root lacks.
DatasetSelection select_dataset(const std::string& text, const SequenceOpenOptions& open_options = {});

// "train" → "pt_train.lst"; a name ending in .lst stays; other names throw.
std::string split_list_name(const std::string& split);

}  // namespace wildocc
