#include "core/editing/scan_locks.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "core/common/atomic_file.h"
#include "core/common/folder_lock.h"
#include "core/common/system_names.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kGuardName = "locks/guard";
constexpr auto kGuardWait = std::chrono::seconds(5);  // the guard is held for one small file's read and write

int64_t now_seconds() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string utc_text(int64_t seconds) { return utc_iso8601(static_cast<std::time_t>(seconds)); }

std::string new_token() {
  std::random_device entropy;
  const uint64_t value = (static_cast<uint64_t>(entropy()) << 32) ^ entropy();
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;  // EPERM: alive, another user's
}

// The guard: a short flock, waited for (its holders keep it for milliseconds).
FolderLock take_guard(const fs::path& dir) {
  const auto until = std::chrono::steady_clock::now() + kGuardWait;
  for (;;) {
    LockHolder holder;
    if (auto lock = FolderLock::try_acquire(dir, "wildocc scan locks", &holder, LockMode::Exclusive, kGuardName))
      return std::move(*lock);
    if (std::chrono::steady_clock::now() > until) throw FolderBusy(FolderLock::lock_file(dir, kGuardName), holder);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}
}  // namespace

std::string ScanLockHolder::describe() const {
  std::string text = user.empty() ? "another labeller" : user;
  text += " (" + (program.empty() ? std::string("unknown program") : program);
  if (pid > 0) text += ", pid " + std::to_string(pid);
  if (!host.empty()) text += " on " + host;
  if (!since.empty()) text += ", since " + since;
  return text + ")";
}

ScanHeld::ScanHeld(const fs::path& lock, uint32_t frame, ScanLockHolder holder)
    : DataError(lock, "scan " + layout::frame_name(frame) + " is being edited by " + holder.describe() +
                          "; it opens read-only until they save or undo their edits"),
      frame_(frame),
      holder_(std::move(holder)) {}

int ScanLocks::stale_after_seconds() {
  if (const char* text = std::getenv("WILDOCC_SCAN_LOCK_TIMEOUT"); text && *text) {
    const int value = std::atoi(text);
    if (value > 0) return value;
  }
  return 120;
}

ScanLocks::ScanLocks(fs::path labels_dir, std::string user, std::string program)
    : dir_(std::move(labels_dir)),
      user_(std::move(user)),
      program_(std::move(program)),
      host_(this_host_name()),
      token_(new_token()),
      pid_(static_cast<long>(::getpid())) {}

ScanLocks::~ScanLocks() {
  try {
    release_all();
  } catch (...) {  // a destructor never throws: a lock file left behind goes stale with our process
  }
}

fs::path ScanLocks::lock_path(uint32_t frame) const {
  return dir_ / ".wildocc" / "locks" / (layout::frame_name(frame) + ".json");
}

std::optional<ScanLockHolder> ScanLocks::read_holder(uint32_t frame) const {
  const fs::path file = lock_path(frame);
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  ScanLockHolder h;
  try {
    const auto j = nlohmann::json::parse(read_file(file));
    h.user = j.value("user", "");
    h.program = j.value("program", "");
    h.host = j.value("host", "");
    h.token = j.value("token", "");
    h.since = j.value("since", "");
    h.pid = j.value("pid", 0L);
    h.heartbeat = j.value("heartbeat", int64_t{0});
  } catch (const std::exception&) {
    return std::nullopt;  // torn by hand or empty: nobody can be named, and writes are atomic, so nobody holds it
  }
  return h;
}

void ScanLocks::write_holder(uint32_t frame, const std::string& since) const {
  const nlohmann::json j{{"user", user_},   {"program", program_}, {"host", host_},           {"pid", pid_},
                         {"token", token_}, {"since", since},      {"heartbeat", now_seconds()}};
  write_file_atomically(lock_path(frame), j.dump(1) + "\n");
}

bool ScanLocks::stale(const ScanLockHolder& h) const {
  if (h.host == host_ && !process_alive(h.pid)) return true;
  return now_seconds() - h.heartbeat > stale_after_seconds();
}

void with_folder_guard(const fs::path& labels_dir, const std::function<void()>& work) {
  const FolderLock guard = take_guard(labels_dir);
  work();
}

void ScanLocks::under_guard(const std::function<void()>& work) const { with_folder_guard(dir_, work); }

ScanLocks::Claim ScanLocks::claim(uint32_t frame) {
  Claim claim;
  under_guard([&] {
    const std::optional<ScanLockHolder> on_disk = read_holder(frame);
    if (on_disk && on_disk->token != token_) {
      if (!stale(*on_disk)) {
        claim.other = on_disk;
        held_.erase(frame);
        return;
      }
      claim.taken_over = on_disk;
    }
    const std::string since = on_disk && on_disk->token == token_ ? on_disk->since : utc_text(now_seconds());
    write_holder(frame, since);
    held_[frame] = since;
    claim.held = true;
  });
  return claim;
}

void ScanLocks::require(uint32_t frame) {
  const Claim c = claim(frame);
  if (!c.held) throw ScanHeld(lock_path(frame), frame, *c.other);
}

void ScanLocks::release(uint32_t frame) {
  if (!held_.erase(frame)) return;
  under_guard([&] {
    const auto on_disk = read_holder(frame);
    if (!on_disk || on_disk->token != token_) return;  // taken over meanwhile: not ours to remove
    std::error_code ignored;
    fs::remove(lock_path(frame), ignored);
  });
}

void ScanLocks::release_all() {
  for (uint32_t frame : held()) release(frame);
}

std::vector<uint32_t> ScanLocks::held() const {
  std::vector<uint32_t> out;
  for (const auto& entry : held_) out.push_back(entry.first);
  return out;
}

std::optional<ScanLockHolder> ScanLocks::other_holder(uint32_t frame) const {
  const auto on_disk = read_holder(frame);
  if (!on_disk || on_disk->token == token_ || stale(*on_disk)) return std::nullopt;
  return on_disk;
}

std::vector<uint32_t> ScanLocks::heartbeat() {
  std::vector<uint32_t> lost;
  if (held_.empty()) return lost;
  under_guard([&] {
    for (const auto& [frame, since] : held_) {
      const auto on_disk = read_holder(frame);
      if (on_disk && on_disk->token != token_) lost.push_back(frame);
      else write_holder(frame, since);  // also puts back a lock file someone removed by hand
    }
  });
  for (uint32_t frame : lost) held_.erase(frame);
  return lost;
}

bool ScanLocks::still_ours(uint32_t frame) const {
  const auto on_disk = read_holder(frame);
  return held_.count(frame) && on_disk && on_disk->token == token_;
}

}  // namespace wildocc
