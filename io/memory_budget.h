#pragma once
// The memory budget of a load: what a header claims is compared with the machine's physical memory
// before anything is allocated, so a corrupt or hostile header is refused with a message instead of
// an allocation of many gigabytes (or std::bad_alloc, or the kernel's OOM killer).
#include <cstdint>
#include <string>

namespace corridor {

// Physical memory of this machine in bytes (0 when unknown).
int64_t physicalMemoryBytes();
// "<what>: too large for memory (N GB claimed)" with the machine's memory when known.
std::string tooLargeForMemory(const std::string& what, int64_t claimedBytes);
// Throws std::runtime_error(tooLargeForMemory(what, bytes)) when `bytes` exceeds 80% of physical memory.
void checkMemoryBudget(const std::string& what, int64_t bytes);

}  // namespace corridor
