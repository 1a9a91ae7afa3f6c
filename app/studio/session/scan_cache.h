#pragma once
// What a scan switch reads from disk — the scan's points and labels, its
// camera image decoded, the points projected into it — kept for the last
// few scans and read ahead for the neighbours in the background, so stepping
// through a sequence waits on neither the disk nor the JPEG decoder.
#include <QImage>
#include <QString>
#include <cstddef>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <vector>

#include "core/rellis/projection.h"
#include "core/rellis/scan.h"
#include "core/rellis/sequence.h"

namespace wildocc {

struct ScanData {
  Scan scan;
  QString image_path;  // empty: the scan has no image
  QImage image;        // decoded; null when the file could not be read
  std::vector<ImagePoint> projected;  // empty without a camera calibration
  QString error;       // the scan could not be read (scan is then empty)
};

class ScanCache {
 public:
  explicit ScanCache(size_t capacity = 6) : capacity_(capacity) {}
  ~ScanCache();
  // Another sequence: forgets everything (reads in flight finish on their own copy).
  void reset(const Sequence& sequence);
  // The scan's data, from the cache, a read ahead in flight, or read now.
  std::shared_ptr<const ScanData> get(size_t scan);
  // Starts reading the scan in the background unless it is cached or in flight.
  void prefetch(size_t scan);
  size_t hits() const { return hits_; }
  size_t misses() const { return misses_; }

 private:
  using Entry = std::shared_future<std::shared_ptr<const ScanData>>;
  void remember(size_t scan, Entry entry);
  std::shared_ptr<const Sequence> sequence_;
  size_t capacity_;
  std::map<size_t, Entry> entries_;
  std::list<size_t> recent_;  // most recent first
  // Evicted reads still in flight: the last handle of an std::async result
  // waits for it when destroyed, so they are kept until done, not dropped on the GUI thread.
  std::vector<Entry> draining_;
  size_t hits_ = 0, misses_ = 0;
};

}  // namespace wildocc
