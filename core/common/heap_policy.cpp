#include "core/common/heap_policy.h"

#include <malloc.h>

#include <climits>

namespace wildocc {

void keep_freed_memory_on_the_heap(size_t mmap_threshold, size_t trim_threshold) {
  auto as_int = [](size_t bytes) { return static_cast<int>(bytes < INT_MAX ? bytes : INT_MAX); };
  mallopt(M_MMAP_THRESHOLD, as_int(mmap_threshold));
  mallopt(M_TRIM_THRESHOLD, as_int(trim_threshold));
}

}  // namespace wildocc
