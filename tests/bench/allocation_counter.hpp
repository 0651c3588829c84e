#pragma once
// Counts heap allocations in a benchmark binary (global operator new is replaced in
// allocation_counter.cpp), to show that a steady-state cycle allocates nothing.
#include <cstdint>

namespace contactfusion::bench {
/// Number of heap allocations (malloc family, hence also operator new) since the process started.
std::uint64_t AllocationCount();
/// False where the counter cannot replace malloc (under AddressSanitizer, which owns it).
bool AllocationsCounted();
}  // namespace contactfusion::bench
