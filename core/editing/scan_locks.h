#pragma once
// Several labellers on one labels folder at once (issue 39, item 5): a lock
// per scan, held while that scan has unsaved edits or is being saved. The
// folder itself is then held shared by every studio (core/common/folder_lock.h),
// which still keeps `generate` (exclusive) out.
//
// A scan's lock is the file DIR/.wildocc/locks/NNNNNN.json naming its holder:
// user, program, pid, host, an instance token (two editors in one process are
// two holders), since when, and a heartbeat the holder rewrites every
// kHeartbeatSeconds. A holder is stale, and its lock is taken over with a
// message, when
//   - it is on this host and its process is gone (killed, crashed): at once;
//   - its heartbeat is older than stale_after() (a dead host, a host that
//     lost the network): 120 s, or WILDOCC_SCAN_LOCK_TIMEOUT seconds.
// flock alone cannot do this: a lock of a dead NFS client stays until that
// client reboots. Taking, taking over, the heartbeat and releasing each run
// under the folder's short guard lock (DIR/.wildocc/locks/guard, flock), so
// two takers of one stale lock cannot both win.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace wildocc {

struct ScanLockHolder {
  std::string user, program, host, token, since;  // since: UTC, ISO 8601
  long pid = 0;
  int64_t heartbeat = 0;  // seconds since the epoch, the holder's clock
  // "alice (wildocc-studio, pid 123 on host, since 2026-12-24T11:00:00Z)"
  std::string describe() const;
};

// Another labeller holds the scan.
class ScanHeld : public DataError {
 public:
  ScanHeld(const std::filesystem::path& lock, uint32_t frame, ScanLockHolder holder);
  uint32_t frame() const { return frame_; }
  const ScanLockHolder& holder() const { return holder_; }

 private:
  uint32_t frame_;
  ScanLockHolder holder_;
};

// Runs `work` under the folder's guard lock (DIR/.wildocc/locks/guard), for
// a read-modify-write of a folder-wide file the labellers share (review.json,
// history.bin). Waits up to 5 s for it, then throws FolderBusy.
void with_folder_guard(const std::filesystem::path& labels_dir, const std::function<void()>& work);

class ScanLocks {
 public:
  static constexpr int kHeartbeatSeconds = 30;
  static int stale_after_seconds();  // WILDOCC_SCAN_LOCK_TIMEOUT, else 120

  ScanLocks(std::filesystem::path labels_dir, std::string user, std::string program);
  ~ScanLocks();  // releases every lock still held
  ScanLocks(const ScanLocks&) = delete;
  ScanLocks& operator=(const ScanLocks&) = delete;

  struct Claim {
    bool held = false;                        // this instance holds the scan now
    std::optional<ScanLockHolder> other;      // who holds it instead (when not held)
    std::optional<ScanLockHolder> taken_over; // a stale holder whose lock was taken
  };
  // Takes the scan's lock (or finds it already ours). Throws DataError when
  // the lock files cannot be written.
  Claim claim(uint32_t frame);
  // claim(), throwing ScanHeld when another holds it.
  void require(uint32_t frame);
  void release(uint32_t frame);
  void release_all();
  bool holds(uint32_t frame) const { return held_.count(frame) > 0; }
  std::vector<uint32_t> held() const;
  // Another live holder of the scan, if any (nullopt: free, stale, or ours).
  std::optional<ScanLockHolder> other_holder(uint32_t frame) const;
  // Rewrites the heartbeat of every lock held; returns the scans whose lock
  // was taken over by another meanwhile (they are no longer held).
  std::vector<uint32_t> heartbeat();
  // Whether the scan's lock on disk still names this instance (before a save).
  bool still_ours(uint32_t frame) const;

  const std::filesystem::path& folder() const { return dir_; }
  std::filesystem::path lock_path(uint32_t frame) const;
  // Runs `work` under the folder's guard lock (for a read-modify-write of a
  // folder-wide file shared by the labellers: review.json, history.bin).
  void under_guard(const std::function<void()>& work) const;

 private:
  std::optional<ScanLockHolder> read_holder(uint32_t frame) const;
  void write_holder(uint32_t frame, const std::string& since) const;
  bool stale(const ScanLockHolder& holder) const;

  std::filesystem::path dir_;
  std::string user_, program_, host_, token_;
  long pid_;
  std::map<uint32_t, std::string> held_;  // frame -> since
};

}  // namespace wildocc
