#include "app/studio/session/scan_cache.h"

#include <algorithm>
#include <system_error>

namespace wildocc {

namespace {
// Runs on any thread: QImage (not QPixmap) may be decoded off the GUI thread.
std::shared_ptr<const ScanData> read_scan_data(const Sequence& sequence, size_t scan) {
  auto data = std::make_shared<ScanData>();
  if (const auto image = sequence.image_path(scan)) {
    data->image_path = QString::fromStdString(image->string());
    data->image.load(data->image_path);
  }
  try {
    data->scan = sequence.load_scan(scan);
    if (sequence.calibration().camera_ready()) data->projected = project_scan(data->scan, sequence.calibration());
  } catch (const std::exception& e) {
    data->error = QString::fromStdString(e.what());
  }
  return data;
}
}  // namespace

namespace {
bool ready(const std::shared_future<std::shared_ptr<const ScanData>>& entry) {
  return entry.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}
}  // namespace

// Reads in flight hold their own copy of the sequence. Dropping the last
// handle of one waits for it (std::async), so no read outlives the cache.
ScanCache::~ScanCache() = default;

void ScanCache::reset(const Sequence& sequence) {
  entries_.clear();
  draining_.clear();
  recent_.clear();
  sequence_ = std::make_shared<const Sequence>(sequence);
}

void ScanCache::remember(size_t scan, Entry entry) {
  entries_[scan] = std::move(entry);
  recent_.remove(scan);
  recent_.push_front(scan);
  while (recent_.size() > capacity_) {
    const size_t oldest = recent_.back();
    recent_.pop_back();
    if (!ready(entries_[oldest])) draining_.push_back(entries_[oldest]);
    entries_.erase(oldest);
  }
  std::erase_if(draining_, ready);
}

std::shared_ptr<const ScanData> ScanCache::get(size_t scan) {
  if (!sequence_ || scan >= sequence_->size()) return std::make_shared<const ScanData>();
  if (const auto it = entries_.find(scan); it != entries_.end()) {
    ++hits_;
    Entry entry = it->second;
    remember(scan, entry);
    return entry.get();
  }
  ++misses_;
  std::promise<std::shared_ptr<const ScanData>> now;
  now.set_value(read_scan_data(*sequence_, scan));
  Entry entry = now.get_future().share();
  remember(scan, entry);
  return entry.get();
}

void ScanCache::prefetch(size_t scan) {
  if (!sequence_ || scan >= sequence_->size() || entries_.count(scan)) return;
  std::shared_ptr<const Sequence> sequence = sequence_;
  Entry entry;
  try {
    entry = std::async(std::launch::async, [sequence, scan] { return read_scan_data(*sequence, scan); }).share();
  } catch (const std::system_error&) {
    return;  // no thread to read ahead with: the scan is read when asked for
  }
  remember(scan, std::move(entry));
  // The scan just asked for stays the most recent.
  if (recent_.size() > 1) {
    recent_.remove(scan);
    recent_.insert(std::next(recent_.begin()), scan);
  }
}

}  // namespace wildocc
