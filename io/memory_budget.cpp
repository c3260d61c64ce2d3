#include "io/memory_budget.h"

#include <unistd.h>

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace corridor {

int64_t physicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? int64_t(pages) * int64_t(pageSize) : 0;
}

std::string tooLargeForMemory(const std::string& what, int64_t claimedBytes) {
  constexpr double kGb = 1e9;
  std::ostringstream s;
  s << std::setprecision(3) << what << ": too large for memory (" << double(claimedBytes) / kGb
    << " GB claimed";
  if (const int64_t ram = physicalMemoryBytes(); ram > 0)
    s << ", this machine has " << double(ram) / kGb << " GB";
  s << ")";
  return s.str();
}

void checkMemoryBudget(const std::string& what, int64_t bytes) {
  const int64_t ram = physicalMemoryBytes();
  if (ram > 0 && double(bytes) > 0.8 * double(ram)) throw std::runtime_error(tooLargeForMemory(what, bytes));
}

}  // namespace corridor
