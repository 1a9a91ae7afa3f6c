#pragma once
// What `wildocc info` shows of a sequence: counts, class histogram,
// trajectory length, and every problem found while reading all of it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace wildocc {

class Sequence;
class Progress;

struct SequenceReport {
  size_t scans = 0;
  size_t records = 0;
  size_t points = 0;  // non-zero records
  size_t images = 0;
  bool labelled = false;
  double trajectory_length = 0;
  std::map<uint16_t, size_t> class_histogram;  // raw id → points
  std::vector<std::string> problems;
};

// Reads every scan (in parallel); a scan that fails to read is a problem, not an abort.
// `scans`: only these (e.g. a split's); empty reads every scan.
SequenceReport inspect_sequence(const Sequence& sequence, Progress& progress, const std::vector<size_t>& scans = {});

}  // namespace wildocc
