#pragma once
// The BLAS thread count of the process. The adaptation work shares two cores with the real-time
// loop: a multi-threaded OpenBLAS spins its threads on both and ran a synthesis 14x slower on a
// busy machine (6.2 s against 0.45 s). Every entry point fixes the count: the executables at
// start-up (configurable), the library's synthesis and identification on first use (the process
// default, unless the application set one).

namespace midaas::platform {

// The process default: MIDAAS_BLAS_THREADS when it holds a positive integer, else 1.
int default_blas_threads();

// Sets the count (n >= 1) and remembers that the application chose it. Returns false when the
// process has no OpenBLAS to tell (another BLAS, single-threaded or configured by its own means).
bool set_blas_threads(int n);

// Applies the process default once, unless set_blas_threads was called before.
void ensure_blas_threads();

}  // namespace midaas::platform
