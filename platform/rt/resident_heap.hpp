#pragma once
// Keeps freed heap memory in the process: glibc malloc neither trims the heap nor serves large
// blocks with mmap. Under mlockall(MCL_FUTURE) every page handed back to the kernel would be
// faulted in and locked again at its next use, and each munmap takes the address-space lock all
// threads share; the adaptation thread's cycle allocates and frees matrices of megabytes. The
// heap then stays at its peak (midaas-fcs locks it anyway). Measured on the envelope synthesis
// benchmark: tests/bench_synthesis (README).

namespace midaas::platform {

// Process-wide; call before the threads that allocate start. A malloc that does not take the
// settings (a sanitizer's) changes the timing only.
void keep_heap_resident();

}  // namespace midaas::platform
