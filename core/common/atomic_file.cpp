#include "core/common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

// This machine's name, cut to what may stand in a file name: containers on
// two nodes give their jobs the same pids, so the pid alone does not tell
// two writers of one shared folder apart.
std::string host_for_file_names() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  std::string host;
  for (const char* p = name; *p && host.size() < 32; ++p)
    host += std::isalnum(static_cast<unsigned char>(*p)) || *p == '-' || *p == '.' ? *p : '_';
  return host.empty() ? "host" : host;
}

// Eight random bytes in hex: two containers may share a host name too.
std::string random_hex() {
  std::random_device device;
  const uint64_t value = (uint64_t{device()} << 32) ^ device();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(value));
  return hex;
}

// TARGET.tmp-HOST-PID-RANDOM-N. The cleanup of a killed part and the tests
// look for ".tmp-" (generate_shard.cpp): keep it.
fs::path temporary_path_for(const fs::path& target) {
  static const std::string host = host_for_file_names();
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += ".tmp-" + host + "-" + std::to_string(::getpid()) + "-" + random_hex() + "-" + std::to_string(counter++);
  return tmp;
}

void fsync_path(const fs::path& path, int flags) {
  int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw DataError(path, std::string("cannot open for sync: ") + std::strerror(errno));
  int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw DataError(path, std::string("fsync failed: ") + std::strerror(errno));
}

void commit(const fs::path& tmp, const fs::path& target) {
  fsync_path(tmp, O_RDONLY);
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw DataError(target, "cannot replace file: " + ec.message());
  }
  fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fsync_path(folder, O_RDONLY | O_DIRECTORY);
}

// Fault injection for the tests of disk-full handling (tests/core/
// test_reliability.cpp, tests/cli): WILDOCC_FAIL_WRITES=TEXT makes every
// atomic write whose target's file name contains TEXT fail once its temporary
// file is written, exactly as a full disk would at the last block.
void inject_write_fault(const fs::path& target, const fs::path& tmp) {
  const char* pattern = std::getenv("WILDOCC_FAIL_WRITES");
  if (!pattern || !*pattern || target.filename().string().find(pattern) == std::string::npos) return;
  throw DataError(tmp, std::string("write failed: ") + std::strerror(ENOSPC) + " (injected by WILDOCC_FAIL_WRITES)");
}

void ensure_parent(const fs::path& target) {
  if (!target.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw DataError(target, "cannot create folder: " + ec.message());
}

}  // namespace

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  write_file_atomically(target, [&](const fs::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw DataError(tmp, std::string("cannot create: ") + std::strerror(errno));
    size_t written = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
    bool ok = written == bytes.size() && std::fflush(f) == 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw DataError(tmp, std::string("write failed: ") + std::strerror(errno));
  });
}

void write_file_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write_to) {
  ensure_parent(target);
  const fs::path tmp = temporary_path_for(target);
  try {
    write_to(tmp);
    if (!fs::exists(tmp)) throw DataError(target, "writer produced no file");
    inject_write_fault(target, tmp);
    commit(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw DataError(file, "read failed");
  return std::move(buffer).str();
}

}  // namespace wildocc
