#include "platform/rt/resident_heap.hpp"

#include <malloc.h>

namespace midaas::platform {

void keep_heap_resident() {
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
}

}  // namespace midaas::platform
