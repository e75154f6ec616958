#include <map>
#include <string>
#include <system_error>
#include <thread>

#include "schedulers.hpp"

namespace tether::detail {

namespace {

void worker_loop(std::vector<NodeRunner*> mine, Notifier& wake, RunShared& shared) {
  for (;;) {
    if (shared.abort.load(std::memory_order_relaxed)) return;
    uint32_t seen = wake.epoch();
    bool did = false, all_done = true;
    for (NodeRunner* r : mine) {
      if (r->done) continue;
      if (r->is_source) {
        r->fire_source();
        did = true;
      } else {
        // A bounded batch so that nodes sharing the thread take turns.
        // Abandoning (second stop request, failure) is looked at between two messages.
        for (int k = 0; k < 64 && !shared.abort.load(std::memory_order_relaxed) && r->try_fire();
             ++k)
          did = true;
      }
      if (!r->done) all_done = false;
    }
    if (all_done) return;
    if (!did) wake.wait(seen, shared.spin_ns, 100'000'000);
  }
}

}  // namespace

void run_realtime(Runners& runners, RunShared& shared) {
  // Threads: a source always has its own; other nodes have their own unless they name one.
  std::vector<std::vector<NodeRunner*>> groups;
  std::map<std::string, size_t> named;
  for (auto& r : runners) {
    const std::string& t = r->gn.desc.thread;
    if (t.empty() || r->is_source) {
      groups.push_back({r.get()});
    } else {
      auto it = named.find(t);
      if (it == named.end()) {
        named[t] = groups.size();
        groups.push_back({r.get()});
      } else {
        groups[it->second].push_back(r.get());
      }
    }
  }
  std::vector<std::unique_ptr<Notifier>> wakers;
  for (size_t g = 0; g < groups.size(); ++g) {
    wakers.push_back(std::make_unique<Notifier>());
    std::lock_guard<std::mutex> lock(shared.wakers_mutex);
    shared.wakers.push_back(wakers.back().get());
    for (NodeRunner* r : groups[g]) {
      r->thread = static_cast<int>(g) + 1;
      for (EdgeQueue* q : r->inputs)
        if (q) q->consumer = wakers.back().get();
    }
  }
  std::vector<std::thread> threads;
  for (size_t g = 0; g < groups.size(); ++g) {
    try {
      threads.emplace_back(worker_loop, groups[g], std::ref(*wakers[g]), std::ref(shared));
    } catch (const std::system_error& e) {
      // Out of threads (a process or memory limit): end the threads that started, cleanly.
      shared.fail(groups[g].front()->gn.desc.name,
                  "cannot start thread " + std::to_string(g + 1) + " of " +
                      std::to_string(groups.size()) + " (" + e.what() +
                      "): the system's limit on threads or memory (ulimit -u, ulimit -v, "
                      "/proc/sys/kernel/threads-max) is reached; let nodes share threads "
                      "with `thread: NAME` in the graph file");
      break;
    }
  }
  for (auto& t : threads) t.join();
  std::lock_guard<std::mutex> lock(shared.wakers_mutex);
  shared.wakers.clear();
}

}  // namespace tether::detail
