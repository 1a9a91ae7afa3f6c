#pragma once
// glibc's heap policy for programs that allocate and free the same large
// buffers again and again. On the 2-core VMs this project is measured on,
// every fresh page faults at ~10 µs (paravirtualized), so memory handed back
// to the kernel and asked for again costs more than the work that uses it.
#include <cstddef>

namespace wildocc {

// Blocks up to `mmap_threshold` bytes come from the heap rather than their
// own mapping, and the heap's free top is returned to the kernel only past
// `trim_threshold` bytes. Fixing either turns off glibc's own adjustment of
// both, so both are set.
void keep_freed_memory_on_the_heap(size_t mmap_threshold, size_t trim_threshold);

}  // namespace wildocc
