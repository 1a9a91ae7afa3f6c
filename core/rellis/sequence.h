#pragma once
// A RELLIS-3D sequence folder, opened lazily: opening lists the files and
// reads poses and calibration; scans are read on demand (SPEC §1).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/rellis/calibration.h"
#include "core/rellis/poses.h"
#include "core/rellis/scan.h"

namespace wildocc {

class Ontology;
class Progress;

// Where calibration files are looked for besides the sequence folder (SEQ):
// first SEQ itself, then SEQ's name under the sibling roots the release's zips
// create (…/Rellis_3D/<seq>/ beside …/Rellis-3D/<seq>/), then under each
// calib root (--calib-root DIR: DIR/<seq>/).
struct SequenceOpenOptions {
  std::vector<std::filesystem::path> calib_roots;
};

class Sequence {
 public:
  // Throws DataError for a missing folder or scans folder, an unreadable or
  // malformed poses.txt, a pose count different from the scan count, a
  // malformed calibration file, or a calib.txt whose Tr is not identity
  // (check_kitti_tr_is_identity). Labels, images and calibration are optional.
  static Sequence open(const std::filesystem::path& root, const Ontology& ontology,
                       const SequenceOpenOptions& options = {});
  static Sequence open(const std::filesystem::path& root);  // default ontology

  const std::filesystem::path& root() const { return root_; }
  std::string name() const { return root_.filename().string(); }
  size_t size() const { return frames_.size(); }
  uint32_t frame(size_t i) const { return frames_.at(i); }
  std::optional<size_t> index_of_frame(uint32_t frame) const;

  std::filesystem::path scan_path(size_t i) const;
  std::optional<std::filesystem::path> label_path(size_t i) const;
  std::optional<std::filesystem::path> image_path(size_t i) const;
  bool has_labels() const { return has_labels_dir_; }
  size_t image_count() const;

  const Poses& poses() const { return poses_; }
  const Calibration& calibration() const { return calibration_; }
  const Ontology& ontology() const { return *ontology_; }

  // Reads scan i with its labels when the sequence has them. Throws DataError
  // for any problem of the files, and for label ids the ontology lacks.
  Scan load_scan(size_t i) const;
  // The same, reusing `scan`'s buffers.
  void load_scan_into(size_t i, Scan& scan) const;

  // Problems found without reading scans (missing label or image files,
  // missing, malformed or contradicting calibration, naming what it disables).
  const std::vector<std::string>& problems() const { return problems_; }
  // Facts worth showing that are not problems (a default in use, a duplicate
  // calibration file with the same values).
  const std::vector<std::string>& notes() const { return notes_; }
  // Folders searched for calibration, in order.
  std::vector<std::filesystem::path> calibration_folders() const;

 private:
  Sequence() = default;
  void list_scans();
  void list_labels();
  void list_images();
  void read_calibration();
  template <typename T, typename Read, typename Same>
  std::optional<T> find_calibration(const char* file, const char* key, const std::string& disables, Read read, Same same);

  std::filesystem::path root_;
  const Ontology* ontology_ = nullptr;
  std::vector<uint32_t> frames_;
  std::vector<std::string> scan_files_;   // file names in the scans folder
  std::vector<std::string> label_files_;  // per scan; empty string = missing
  std::vector<std::string> image_files_;  // per scan; empty string = no image
  bool has_labels_dir_ = false;
  Poses poses_;
  Calibration calibration_;
  std::vector<std::string> problems_;
  std::vector<std::string> notes_;
  SequenceOpenOptions options_;
};

}  // namespace wildocc
