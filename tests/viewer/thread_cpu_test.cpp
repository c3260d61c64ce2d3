// The per-thread CPU the viewer's report splits a still's cost by: each thread's time on a core and
// waiting for one (/proc/self/task/*/schedstat), grouped by the role its name says.
#include "ui/thread_cpu.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <thread>

namespace corridor::ui {
namespace {

TEST(ThreadCpu, RolesFollowTheThreadNames) {
  EXPECT_EQ(threadRole(100, 100, "corridor"), ThreadRole::Ui);
  EXPECT_EQ(threadRole(101, 100, kRenderThreadName), ThreadRole::Render);
  EXPECT_EQ(threadRole(102, 100, "llvmpipe-1"), ThreadRole::Llvmpipe);
  EXPECT_EQ(threadRole(103, 100, "corridor"), ThreadRole::Other);  // e.g. a TBB worker
}

// A thread named as the render worker spins for 60 ms of its own CPU between two snapshots: the
// delta books that time to the render role (not to the UI thread, which only waited), within the
// scheduler's accounting.
TEST(ThreadCpu, SnapshotsBookAThreadsCpuToItsRole) {
  ThreadCpuSnapshot before = takeThreadCpuSnapshot();
  ASSERT_TRUE(before.valid) << "/proc/self/task/*/schedstat not readable";
  std::atomic<double> spunMs{0};
  ThreadCpuSnapshot during;
  std::thread worker([&] {
    pthread_setname_np(pthread_self(), kRenderThreadName);
    const double start = callingThreadCpuMs();
    volatile double sink = 0;
    while (callingThreadCpuMs() - start < 60.0)
      for (int i = 0; i < 1000; ++i) sink = sink + 1e-9 * i;
    spunMs = callingThreadCpuMs() - start;
    during = takeThreadCpuSnapshot();  // before the thread ends (ended threads are left out)
  });
  worker.join();
  const ThreadCpuDelta d = threadCpuBetween(before, during);
  EXPECT_GE(d.run(ThreadRole::Render), 0.9 * spunMs) << "spun " << spunMs << " ms";
  EXPECT_LE(d.run(ThreadRole::Render), spunMs + 5.0);
  EXPECT_LT(d.run(ThreadRole::Ui), 30.0) << "the UI thread only waited for the join";
  EXPECT_GE(d.wait(ThreadRole::Render), 0.0);
  EXPECT_EQ(d.run(ThreadRole::Llvmpipe), 0.0);
}

}  // namespace
}  // namespace corridor::ui
