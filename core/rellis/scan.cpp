#include "core/rellis/scan.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <memory>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

uint64_t file_size_or_throw(const fs::path& file) {
  std::error_code ec;
  auto size = fs::file_size(file, ec);
  if (ec) throw DataError(file, "cannot read file size: " + ec.message());
  return size;
}

// A read-only, pre-faulted mapping of a whole file. Reading a 2 MB scan into
// fresh heap memory cost 5-7 ms on the 2-core VMs (page faults); mapping the
// page cache with MAP_POPULATE took 0.1 ms.
class MappedFile {
 public:
  explicit MappedFile(const fs::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY);
    if (fd < 0) throw DataError(file, std::string("cannot open file: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      throw DataError(file, "cannot stat file");
    }
    size_ = static_cast<size_t>(st.st_size);
    if (size_ > 0) {
      data_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (data_ == MAP_FAILED) {
        ::close(fd);
        throw DataError(file, std::string("cannot map file: ") + std::strerror(errno));
      }
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_ && data_ != MAP_FAILED) ::munmap(data_, size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  template <typename T>
  const T* as() const { return static_cast<const T*>(data_); }
  size_t size() const { return size_; }

 private:
  void* data_ = nullptr;
  size_t size_ = 0;
};

bool is_zero_record(const LidarPoint& p) { return p.x == 0.0f && p.y == 0.0f && p.z == 0.0f; }

}  // namespace

uint32_t scan_record_count(const fs::path& bin_file) {
  const uint64_t size = file_size_or_throw(bin_file);
  if (size % sizeof(LidarPoint) != 0)
    throw DataError(bin_file, "size " + std::to_string(size) + " bytes is not a multiple of 16 (x y z intensity float32)");
  return static_cast<uint32_t>(size / sizeof(LidarPoint));
}

Scan read_scan(const fs::path& bin_file, const std::optional<fs::path>& label_file) {
  Scan scan;
  read_scan_into(scan, bin_file, label_file);
  return scan;
}

void read_scan_into(Scan& scan, const fs::path& bin_file, const std::optional<fs::path>& label_file) {
  const MappedFile bin(bin_file);
  if (bin.size() % sizeof(LidarPoint) != 0)
    throw DataError(bin_file, "size " + std::to_string(bin.size()) +
                                  " bytes is not a multiple of 16 (x y z intensity float32)");
  const auto records = static_cast<uint32_t>(bin.size() / sizeof(LidarPoint));
  std::optional<MappedFile> labels;
  if (label_file) {
    labels.emplace(*label_file);
    if (labels->size() % 4 != 0)
      throw DataError(*label_file, "size " + std::to_string(labels->size()) + " is not a multiple of 4 (uint32 labels)");
    if (labels->size() / 4 != records)
      throw DataError(*label_file, std::to_string(labels->size() / 4) + " labels for " + std::to_string(records) +
                                       " records in " + bin_file.filename().string());
  }
  const LidarPoint* r = bin.as<LidarPoint>();
  size_t returns = 0;
  for (uint32_t i = 0; i < records; ++i) {
    const LidarPoint& p = r[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.intensity))
      throw DataError(bin_file, "record " + std::to_string(i) + " has a NaN or infinite value");
    returns += !is_zero_record(p);
  }
  scan.record_count = records;
  scan.labelled = label_file.has_value();
  scan.points.resize(returns);
  scan.record_index.resize(returns);
  scan.labels.resize(label_file ? returns : 0);
  const uint32_t* words = labels ? labels->as<uint32_t>() : nullptr;
  size_t out = 0;
  for (uint32_t i = 0; i < records; ++i) {
    if (is_zero_record(r[i])) continue;
    scan.points[out] = r[i];
    scan.record_index[out] = i;
    if (words) scan.labels[out] = static_cast<uint16_t>(words[i] & 0xFFFFu);
    ++out;
  }
}

void write_scan(const fs::path& bin_file, const std::vector<LidarPoint>& records) {
  write_file_atomically(bin_file, std::string_view(reinterpret_cast<const char*>(records.data()),
                                                        records.size() * sizeof(LidarPoint)));
}

void write_labels(const fs::path& label_file, const std::vector<uint16_t>& labels) {
  std::vector<uint32_t> words(labels.begin(), labels.end());
  write_file_atomically(label_file, std::string_view(reinterpret_cast<const char*>(words.data()),
                                                          words.size() * sizeof(uint32_t)));
}

}  // namespace wildocc
