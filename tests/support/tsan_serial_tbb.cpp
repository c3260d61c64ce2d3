// Linked into every executable of a ThreadSanitizer build (CORRIDOR_TSAN). oneTBB is not
// instrumented, so TSan cannot see how it orders work between its threads and reports its task
// hand-offs (and stack reuse after a parallel_for) as races. Limiting TBB to one thread keeps every
// parallel_for on its calling thread; the threads the project starts itself (the viewer's render
// worker and scan loader) still run concurrently and are what the stage checks.
#include <tbb/global_control.h>

namespace {
const tbb::global_control serialTbb(tbb::global_control::max_allowed_parallelism, 1);
}  // namespace
