#pragma once
// One writer per output or labels folder: DIR/.wildocc/lock, held with an
// advisory flock(2) for as long as the FolderLock lives. The kernel drops the
// lock when its holder exits or is killed, so a stale lock (the file left by a
// dead process) is taken over by the next writer with no guessing about pids;
// on NFS, flock is carried by the lock manager across hosts. The file names
// the holder (pid, host, program, since when) for the refusal message.
// Within one process the lock is shared, but for an exclusive use of a folder
// held shared here (the studio, whose labels other labellers may edit at
// once): that is refused like another process's hold.
// Shared mode: the parts of a sharded `wildocc generate` (each writes only its
// own windows' files) hold the folder together, and still keep out a whole run
// or the studio, which take it exclusively. A named lock (DIR/.wildocc/NAME)
// keeps two copies of one part from running at once.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/common/error.h"

namespace wildocc {

struct LockHolder {
  long pid = 0;
  std::string host, program, since;  // since: UTC, ISO 8601
  std::string describe() const;      // "wildocc generate (pid 123 on host, since 2026-12-16T13:00:00Z)"
};

// Another process holds the folder.
class FolderBusy : public DataError {
 public:
  FolderBusy(const std::filesystem::path& folder, LockHolder holder);
  const LockHolder& holder() const { return holder_; }

 private:
  LockHolder holder_;
};

// The folder can be written but no lock can be had on it (flock fails: NFS
// without a lock manager, ENOLCK). Not "busy": nobody is known to hold it,
// and nobody could be kept out either.
class LockUnavailable : public DataError {
 public:
  using DataError::DataError;
};

enum class LockMode { Exclusive, Shared };

class FolderLock {
 public:
  // Takes DIR's lock (creating DIR/.wildocc); throws FolderBusy naming the
  // holder, LockUnavailable when flock fails, or DataError when the lock
  // file can be neither made nor opened. A lock file this user may only read
  // (a group-shared folder, mode 0644) is opened read-only and locked all the
  // same (flock needs no write access); the holder's name is then not written.
  // Tests: WILDOCC_FAIL_LOCK=open makes the read-write open fail (EACCES),
  // WILDOCC_FAIL_LOCK=flock makes flock fail (ENOLCK): root passes every
  // permission check, so a test cannot make them fail otherwise.
  static FolderLock acquire(const std::filesystem::path& dir, const std::string& program,
                            LockMode mode = LockMode::Exclusive, const std::string& name = "lock");
  // The same, but returns nullopt (and the holder) instead of throwing FolderBusy.
  static std::optional<FolderLock> try_acquire(const std::filesystem::path& dir, const std::string& program,
                                               LockHolder* holder = nullptr, LockMode mode = LockMode::Exclusive,
                                               const std::string& name = "lock");
  // Who holds DIR now, if anyone (this process included).
  static std::optional<LockHolder> holder_of(const std::filesystem::path& dir, const std::string& name = "lock");
  static std::filesystem::path lock_file(const std::filesystem::path& dir, const std::string& name = "lock");

  FolderLock(FolderLock&&) noexcept = default;
  FolderLock& operator=(FolderLock&&) noexcept = default;
  ~FolderLock();
  const std::filesystem::path& folder() const;

  struct Held;

 private:
  explicit FolderLock(std::shared_ptr<Held> held) : held_(std::move(held)) {}
  std::shared_ptr<Held> held_;
};

}  // namespace wildocc
