#include "ui/thread_cpu.h"

#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace corridor::ui {

namespace {

bool readSmallFile(const std::string& path, char* buffer, size_t size) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return false;
  size_t n = std::fread(buffer, 1, size - 1, f);
  std::fclose(f);
  buffer[n] = '\0';
  return n > 0;
}

}  // namespace

double callingThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

ThreadRole threadRole(int tid, int pid, const std::string& name) {
  if (tid == pid) return ThreadRole::Ui;
  if (name == kRenderThreadName) return ThreadRole::Render;
  if (name.rfind("llvmpipe", 0) == 0) return ThreadRole::Llvmpipe;
  return ThreadRole::Other;
}

ThreadCpuSnapshot takeThreadCpuSnapshot() {
  ThreadCpuSnapshot snapshot;
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return snapshot;
  const int pid = int(getpid());
  while (dirent* entry = readdir(dir)) {
    char* end = nullptr;
    const long tid = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0') continue;
    const std::string base = std::string("/proc/self/task/") + entry->d_name;
    char stat[128], comm[64];
    if (!readSmallFile(base + "/schedstat", stat, sizeof stat)) continue;
    if (!readSmallFile(base + "/comm", comm, sizeof comm)) continue;
    comm[std::strcspn(comm, "\n")] = '\0';
    long long run = 0, wait = 0;
    if (std::sscanf(stat, "%lld %lld", &run, &wait) != 2) continue;
    snapshot.threads[int(tid)] = ThreadCpuSnapshot::Times{threadRole(int(tid), pid, comm), run, wait};
  }
  closedir(dir);
  snapshot.valid = !snapshot.threads.empty();
  return snapshot;
}

ThreadCpuDelta threadCpuBetween(const ThreadCpuSnapshot& before, const ThreadCpuSnapshot& after) {
  ThreadCpuDelta delta;
  for (const auto& [tid, now] : after.threads) {
    ThreadCpuSnapshot::Times then{};
    if (auto it = before.threads.find(tid); it != before.threads.end()) then = it->second;
    delta.runMs[int(now.role)] += 1e-6 * double(now.runNs - then.runNs);
    delta.waitMs[int(now.role)] += 1e-6 * double(now.waitNs - then.waitNs);
  }
  return delta;
}

}  // namespace corridor::ui
