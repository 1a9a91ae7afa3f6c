#pragma once
// Why a generated grid is wrong where it is (`wildocc eval --causes`): with the
// synthetic world's exact truth, every wrong voxel gets one cause, so the
// ground-truth pipeline's errors can be counted, mapped and closed one by one
// (docs/ground-truth-pipeline.md, "Where the errors are").
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace wildocc {

class OccupancyGrid;
class Ontology;

enum class ErrorCause : uint8_t {
  kNone = 0,         // right, or ignored in the truth
  kMissing = 1,      // truth occupied, generated empty, and the LiDAR saw the voxel: a hole, over-trimming
  kUnobservable = 2, // truth occupied, generated empty, no LiDAR return in the voxel (crown interiors, shadows)
  kExtraBeside = 3,  // generated occupied, truth empty, next to a truth surface: rims, bridging between objects
  kExtraAway = 4,    // generated occupied, truth empty, no truth surface among its 26 neighbours: blobs, over-extension
  kWrongClass = 5,   // both occupied, classes differ: the vote
  kRight = 6,        // both occupied, same class (not an error; the studio draws it grey)
};
inline constexpr int kErrorCauseCount = 7;
// The truth's "a return of the window lies in this voxel" mask the causes need
// (core/synth/truth.h writes it; mask_lidar until issue 36, which gave that
// name to the voxels rays pass through). The bench's observed columns use it too.
inline constexpr const char* kObservedMask = "mask_lidar_hits";
const char* error_cause_name(ErrorCause cause);  // "missing", "unobservable", ...

// One cause per voxel (kNone where both are empty), C order like the grids. `observed` is the truth's
// per-voxel "the LiDAR saw it" mask (the synthetic truth's mask_lidar_hits). A
// generated 255 counts as empty. Throws Error for grids or a mask of another size.
std::vector<uint8_t> error_cause_grid(const OccupancyGrid& truth, const OccupancyGrid& generated,
                                      const std::vector<uint8_t>& observed);

// Wrong voxels per class and cause: missing, unobservable and wrong-class
// voxels count for the truth's class, extra ones for the generated class.
class ErrorCauseTable {
 public:
  // `only` (optional): count only voxels with only != 0 (eval's --mask).
  void add(const OccupancyGrid& truth, const OccupancyGrid& generated, const std::vector<uint8_t>& observed,
           const std::vector<uint8_t>* only = nullptr);
  void merge(const ErrorCauseTable& other);
  uint64_t at(uint8_t cls, ErrorCause cause) const { return counts_[cls][static_cast<int>(cause)]; }
  uint64_t total(ErrorCause cause) const;
  uint64_t wrong() const;  // every wrong voxel
  bool empty() const { return scans_ == 0; }

 private:
  std::array<std::array<uint64_t, kErrorCauseCount>, 256> counts_{};
  size_t scans_ = 0;
};

std::string format_error_cause_table(const ErrorCauseTable& table, const Ontology& ontology);
std::string error_cause_json(const ErrorCauseTable& table, const Ontology& ontology);

}  // namespace wildocc
