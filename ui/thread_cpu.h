#pragma once
// Where this process' CPU goes, per thread role, between two moments: each thread's CPU time and its
// time waiting on a run queue for a core (/proc/self/task/*/schedstat, nanoseconds), grouped by the
// thread's name. For the viewer's report: what a still frame costs and who took the cores meanwhile.
#include <cstdint>
#include <map>
#include <string>

namespace corridor::ui {

// The name given to the render worker's thread (pthread_setname_np), so reports can tell it apart.
inline constexpr const char* kRenderThreadName = "corridor-render";

enum class ThreadRole { Ui, Render, Llvmpipe, Other };

struct ThreadCpuSnapshot {
  struct Times {
    ThreadRole role = ThreadRole::Other;
    int64_t runNs = 0, waitNs = 0;  // on a core; runnable but waiting for one
  };
  std::map<int, Times> threads;  // by thread id
  bool valid = false;            // /proc/self/task could be read
};

// The role of thread `tid` named `name` in process `pid`: the process' first thread is the UI,
// kRenderThreadName the render worker, "llvmpipe-N" Mesa's rasteriser threads, the rest other (the
// render's TBB workers among them).
ThreadRole threadRole(int tid, int pid, const std::string& name);

ThreadCpuSnapshot takeThreadCpuSnapshot();

// CPU time the calling thread has used, ms (CLOCK_THREAD_CPUTIME_ID).
double callingThreadCpuMs();

// CPU and run-queue wait per role from `before` to `after`, ms; threads that started in between
// count from zero, threads that ended are left out.
struct ThreadCpuDelta {
  double runMs[4] = {0, 0, 0, 0};  // indexed by ThreadRole
  double waitMs[4] = {0, 0, 0, 0};
  double run(ThreadRole r) const { return runMs[int(r)]; }
  double wait(ThreadRole r) const { return waitMs[int(r)]; }
};
ThreadCpuDelta threadCpuBetween(const ThreadCpuSnapshot& before, const ThreadCpuSnapshot& after);

}  // namespace corridor::ui
