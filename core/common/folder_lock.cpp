#include "core/common/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "core/common/system_names.h"

namespace wildocc {
namespace fs = std::filesystem;

struct FolderLock::Held {
  fs::path folder;
  int fd = -1;
  LockMode mode = LockMode::Exclusive;
  std::string program;
  ~Held() {
    if (fd >= 0) ::close(fd);  // closing the descriptor releases the flock
  }
};

namespace {
std::mutex registry_mutex;
// Locks this process holds, by canonical folder: flock is per open file, so a
// second open in the same process would otherwise block on itself.
std::map<std::string, std::weak_ptr<FolderLock::Held>>& registry() {
  static std::map<std::string, std::weak_ptr<FolderLock::Held>> held;
  return held;
}

std::string utc_now() { return utc_iso8601_now(); }

std::string host_name() { return this_host_name(); }

std::string read_descriptor(int fd) {
  std::string text;
  char buffer[4096];
  off_t at = 0;
  for (;;) {
    const ssize_t got = ::pread(fd, buffer, sizeof buffer, at);
    if (got <= 0 || text.size() > 65536) break;
    text.append(buffer, static_cast<size_t>(got));
    at += got;
  }
  return text;
}

LockHolder parse_holder(const std::string& text) {
  LockHolder h;
  try {
    const auto j = nlohmann::json::parse(text);
    h.pid = j.value("pid", 0L);
    h.host = j.value("host", "");
    h.program = j.value("program", "");
    h.since = j.value("since", "");
  } catch (const std::exception&) {
    h.program = "another process (it has not written its name yet)";
  }
  return h;
}

void write_holder(int fd, const fs::path& file, const std::string& program) {
  const std::string text =
      nlohmann::json{{"pid", static_cast<long>(::getpid())}, {"host", host_name()}, {"program", program}, {"since", utc_now()}}.dump() + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw DataError(file, std::string("cannot write the lock file: ") + std::strerror(errno));
}

std::string key_of(const fs::path& dir) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(dir, ec);
  return (ec ? fs::absolute(dir) : canonical).lexically_normal().string();
}

bool injected_fault(const char* what) {
  const char* fault = std::getenv("WILDOCC_FAIL_LOCK");
  return fault && std::strcmp(fault, what) == 0;
}

struct LockFile {
  int fd = -1;
  bool writable = false;
};

// Read-write (and created) when allowed; read-only when the file exists but
// this user may not write it.
LockFile open_lock_file(const fs::path& dir, const fs::path& file) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) throw DataError(dir, "cannot create " + file.parent_path().string() + " for the folder's lock: " + ec.message());
  int fd = injected_fault("open") ? (errno = EACCES, -1)
                                  : ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd >= 0) return {fd, true};
  const int error = errno;
  fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) return {fd, false};
  throw DataError(file, std::string("cannot open the folder's lock file: ") + std::strerror(error));
}

int lock_descriptor(int fd, LockMode mode) {
  if (injected_fault("flock")) return errno = ENOLCK, -1;
  return ::flock(fd, (mode == LockMode::Shared ? LOCK_SH : LOCK_EX) | LOCK_NB);
}
}  // namespace

std::string LockHolder::describe() const {
  std::string text = program.empty() ? "another process" : program;
  if (pid > 0) text += " (pid " + std::to_string(pid) + (host.empty() ? "" : " on " + host) + (since.empty() ? "" : ", since " + since) + ")";
  return text;
}

FolderBusy::FolderBusy(const fs::path& folder, LockHolder holder)
    : DataError(folder, "in use by " + holder.describe() + "; wait for it to finish, or use another folder"),
      holder_(std::move(holder)) {}

fs::path FolderLock::lock_file(const fs::path& dir, const std::string& name) { return dir / ".wildocc" / name; }

std::optional<FolderLock> FolderLock::try_acquire(const fs::path& dir, const std::string& program, LockHolder* holder,
                                                  LockMode mode, const std::string& name) {
  const std::string key = key_of(dir) + "/" + name;
  std::lock_guard guard(registry_mutex);
  if (auto held = registry()[key].lock()) {
    // Held shared here (the studio's labels, open to other labellers too):
    // an exclusive use cannot know that nobody else shares it, so it waits.
    if (held->mode == LockMode::Shared && mode == LockMode::Exclusive) {
      if (holder) *holder = LockHolder{static_cast<long>(::getpid()), host_name(), held->program + " (shared with other labellers)", ""};
      return std::nullopt;
    }
    return FolderLock(held);
  }
  const fs::path file = lock_file(dir, name);
  const LockFile opened = open_lock_file(dir, file);
  const int fd = opened.fd;
  if (lock_descriptor(fd, mode) != 0) {
    const int error = errno;
    const LockHolder other = parse_holder(read_descriptor(fd));
    ::close(fd);
    if (error != EWOULDBLOCK)
      throw LockUnavailable(file,
                            std::string("cannot lock the folder (") + std::strerror(error) +
                                "): its file system keeps no locks, so another writer could not be kept out");
    if (holder) *holder = other;
    return std::nullopt;
  }
  auto held = std::make_shared<Held>();
  held->folder = dir;
  held->fd = fd;
  held->mode = mode;
  held->program = program;
  if (opened.writable) write_holder(fd, file, program);  // a read-only lock file keeps the last holder's name
  registry()[key] = held;
  return FolderLock(held);
}

FolderLock FolderLock::acquire(const fs::path& dir, const std::string& program, LockMode mode, const std::string& name) {
  LockHolder holder;
  std::optional<FolderLock> lock = try_acquire(dir, program, &holder, mode, name);
  if (!lock) throw FolderBusy(dir, holder);
  return std::move(*lock);
}

std::optional<LockHolder> FolderLock::holder_of(const fs::path& dir, const std::string& name) {
  // flock locks belong to open files, not processes: a lock this process
  // holds through another descriptor blocks this look just as another's does.
  const int fd = ::open(lock_file(dir, name).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<LockHolder> holder;
  // Exclusive, so that a shared holder (a studio) shows too; a lock taken
  // only to look is dropped at once.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) holder = parse_holder(read_descriptor(fd));
  ::close(fd);
  return holder;
}

FolderLock::~FolderLock() {
  if (!held_) return;
  std::lock_guard guard(registry_mutex);
  held_.reset();  // the last owner in this process closes the descriptor
}

const fs::path& FolderLock::folder() const { return held_->folder; }

}  // namespace wildocc
