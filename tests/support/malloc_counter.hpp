// SPDX-License-Identifier: BSD-3-Clause
// Counts calls to malloc by interposing it: ordo is linked statically into the test executable
// and SUNDIALS' shared libraries resolve malloc to this one, so operator new, Eigen's
// aligned_malloc and SUNDIALS' own allocations all land here. (EIGEN_RUNTIME_NO_MALLOC would only
// see code compiled with the macro, not the library.) Include in exactly one file of a test
// executable; not usable under the sanitizers, which own malloc.
#pragma once

#include <cstddef>

extern "C" void* __libc_malloc(std::size_t);

namespace ordo::test {
inline bool malloc_counting = false;
inline long malloc_calls = 0;

/// Counts the malloc calls made while it lives.
class MallocCount {
 public:
  MallocCount() {
    malloc_calls = 0;
    malloc_counting = true;
  }
  ~MallocCount() { malloc_counting = false; }
  MallocCount(const MallocCount&) = delete;
  MallocCount& operator=(const MallocCount&) = delete;
  long calls() const { return malloc_calls; }
};
}  // namespace ordo::test

extern "C" void* malloc(std::size_t n) {
  if (ordo::test::malloc_counting) ++ordo::test::malloc_calls;
  return __libc_malloc(n);
}
