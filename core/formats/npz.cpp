#include "core/formats/npz.h"

#include <zip.h>

#include <ctime>

#include <algorithm>
#include <memory>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
struct ArchiveCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
using Archive = std::unique_ptr<zip_t, ArchiveCloser>;

// The declared size is the archive's word only: read in chunks, so a header
// claiming terabytes allocates no more than the member really holds.
constexpr zip_uint64_t kMaxMemberBytes = zip_uint64_t(4) << 30;
constexpr zip_uint64_t kChunkBytes = zip_uint64_t(1) << 20;

std::string read_member(zip_t* archive, zip_uint64_t index, const fs::path& file) {
  zip_stat_t st;
  if (zip_stat_index(archive, index, 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE) || !(st.valid & ZIP_STAT_NAME))
    throw DataError(file, "cannot stat zip member " + std::to_string(index));
  if (st.size > kMaxMemberBytes)
    throw DataError(file, std::string("member ") + st.name + " declares " + std::to_string(st.size) +
                              " bytes, more than the 4 GiB a member may hold");
  std::unique_ptr<zip_file_t, decltype(&zip_fclose)> member(zip_fopen_index(archive, index, 0), &zip_fclose);
  if (!member) throw DataError(file, std::string("cannot open member ") + st.name + ": " + zip_strerror(archive));
  std::string bytes;
  while (bytes.size() < st.size) {
    const size_t have = bytes.size();
    const size_t want = static_cast<size_t>(std::min(kChunkBytes, st.size - have));
    bytes.resize(have + want);
    const zip_int64_t got = zip_fread(member.get(), bytes.data() + have, want);
    if (got <= 0) throw DataError(file, std::string("member ") + st.name + " is shorter than it declares, or corrupt");
    bytes.resize(have + static_cast<size_t>(got));
  }
  return bytes;
}
}  // namespace

std::map<std::string, NpyArray> read_npz(const fs::path& file, const std::function<bool(const std::string&)>& wanted) {
  if (!fs::exists(file)) throw DataError(file, "file does not exist");
  int error = 0;
  Archive archive(zip_open(file.c_str(), ZIP_RDONLY, &error));
  if (!archive) throw DataError(file, "not a readable .npz (zip) archive");
  std::map<std::string, NpyArray> arrays;
  const zip_int64_t count = zip_get_num_entries(archive.get(), 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* raw_name = zip_get_name(archive.get(), static_cast<zip_uint64_t>(i), 0);
    if (!raw_name) throw DataError(file, "zip member " + std::to_string(i) + " has no name");
    std::string name = raw_name;
    const std::string member = name;
    if (name.ends_with(".npy")) name.resize(name.size() - 4);
    if (wanted && !wanted(name)) continue;
    const std::string bytes = read_member(archive.get(), static_cast<zip_uint64_t>(i), file);
    const fs::path origin = file.string() + ":" + member;
    arrays.emplace(name, parse_npy(bytes, origin));
  }
  return arrays;
}

namespace {
// 1980-01-01 00:00 local time (the zip format's first date, stored in local
// time), whatever the time zone.
time_t fixed_member_time() {
  std::tm first{};
  first.tm_year = 80;
  first.tm_mday = 1;
  first.tm_isdst = 0;
  return std::mktime(&first);
}
}  // namespace

void write_npz(const fs::path& file, const std::map<std::string, NpyArray>& arrays) {
  write_file_atomically(file, [&](const fs::path& tmp) {
    int error = 0;
    zip_t* archive = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
    if (!archive) throw DataError(tmp, "cannot create zip archive");
    // libzip reads the buffers at zip_close, so they must outlive the loop.
    std::vector<std::string> buffers;
    buffers.reserve(arrays.size());
    for (const auto& [name, array] : arrays) {
      buffers.push_back(serialize_npy(array));
      zip_source_t* source = zip_source_buffer(archive, buffers.back().data(), buffers.back().size(), 0);
      const zip_int64_t index = source ? zip_file_add(archive, (name + ".npy").c_str(), source, ZIP_FL_OVERWRITE) : -1;
      if (index < 0) {
        if (source) zip_source_free(source);
        zip_discard(archive);
        throw DataError(file, "cannot add member " + name);
      }
      zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), ZIP_CM_DEFLATE, 6);
      // A fixed member time, so the same arrays give the same bytes: libzip
      // stamps a buffer with the time of writing otherwise.
      zip_file_set_mtime(archive, static_cast<zip_uint64_t>(index), fixed_member_time(), 0);
    }
    if (zip_close(archive) != 0) {
      std::string message = zip_strerror(archive);
      zip_discard(archive);
      throw DataError(file, "cannot write zip archive: " + message);
    }
  });
}

}  // namespace wildocc
