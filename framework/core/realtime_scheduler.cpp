#include <map>
#include <string>
#include <system_error>
#include <thread>

#include "schedulers.hpp"

namespace tether::detail {

namespace {

// The nodes some threads run: one thread for a source, a node with Spec::own_thread() or a
// `thread:` name shared by several nodes; several threads for the pool.
struct Group {
  std::string name;  // for traces
  std::vector<NodeRunner*> nodes;
  int threads = 1;
  bool pool = false;
};

// One pass over a node on a thread that owns it: a bounded batch so that nodes sharing the
// thread take turns. Abandoning (second stop request, failure) is looked at between messages.
bool fire_owned(NodeRunner* r, RunShared& shared) {
  if (r->is_source) {
    r->fire_source();
    return true;
  }
  bool did = false;
  for (int k = 0; k < 64 && !shared.abort.load(std::memory_order_relaxed) && r->try_fire(); ++k)
    did = true;
  return did;
}

// The same in the pool: only a node whose blocking outputs have room (so that its pushes
// never wait on a consumer that may need this very worker), held by one worker at a time.
bool fire_pooled(NodeRunner* r, RunShared& shared, int tid, bool& busy_elsewhere) {
  if (!r->outputs_have_room()) return false;
  if (r->claimed.exchange(true, std::memory_order_acquire)) {
    busy_elsewhere = true;
    return false;
  }
  r->thread = tid;
  bool did = false;
  for (int k = 0; k < 64 && !shared.abort.load(std::memory_order_relaxed) &&
                  r->outputs_have_room() && r->try_fire();
       ++k)
    did = true;
  r->claimed.store(false, std::memory_order_release);
  return did;
}

void worker_loop(const Group& g, int tid, Notifier& wake, RunShared& shared) {
  for (;;) {
    if (shared.abort.load(std::memory_order_relaxed)) return;
    uint32_t seen = wake.epoch();
    bool did = false, all_done = true;
    for (NodeRunner* r : g.nodes) {
      if (r->done) continue;
      bool busy_elsewhere = false;
      did |= g.pool ? fire_pooled(r, shared, tid, busy_elsewhere) : fire_owned(r, shared);
      if (!r->done || busy_elsewhere) all_done = false;
    }
    if (all_done) return;
    if (!did) wake.wait(seen, shared.spin_ns, 100'000'000);
  }
}

std::vector<Group> make_groups(Runners& runners, int workers) {
  std::vector<Group> groups;
  std::map<std::string, size_t> named;
  Group pool;
  pool.pool = true;
  for (auto& r : runners) {
    const std::string& t = r->gn.desc.thread;
    if (r->is_source || (t.empty() && (workers < 0 || r->spec.wants_own_thread()))) {
      groups.push_back({r->gn.desc.name, {r.get()}});
    } else if (t.empty()) {
      pool.nodes.push_back(r.get());
    } else {
      auto it = named.find(t);
      if (it == named.end()) {
        named[t] = groups.size();
        groups.push_back({t, {r.get()}});
      } else {
        groups[it->second].nodes.push_back(r.get());
      }
    }
  }
  if (!pool.nodes.empty()) {
    int n = workers > 0 ? workers : static_cast<int>(std::thread::hardware_concurrency());
    // No more workers than nodes: an extra one would only spin.
    pool.threads = std::max(1, std::min(n, static_cast<int>(pool.nodes.size())));
    pool.name = "pool";
    groups.push_back(std::move(pool));
  }
  return groups;
}

}  // namespace

void run_realtime(Runners& runners, RunShared& shared) {
  const std::vector<Group> groups = make_groups(runners, shared.workers);
  std::vector<std::unique_ptr<Notifier>> wakers;
  struct Thread {
    size_t group;
    int tid;
  };
  std::vector<Thread> plan;
  shared.thread_names.assign(1, "main");
  for (size_t g = 0; g < groups.size(); ++g) {
    wakers.push_back(std::make_unique<Notifier>());
    {
      std::lock_guard<std::mutex> lock(shared.wakers_mutex);
      shared.wakers.push_back(wakers.back().get());
    }
    const int first_tid = static_cast<int>(shared.thread_names.size());
    for (int k = 0; k < groups[g].threads; ++k) {
      plan.push_back({g, first_tid + k});
      shared.thread_names.push_back(groups[g].pool ? "pool " + std::to_string(k + 1)
                                                   : groups[g].name);
    }
    for (NodeRunner* r : groups[g].nodes) {
      r->thread = first_tid;
      r->may_block = !groups[g].pool;
      for (EdgeQueue* q : r->inputs)
        if (q) q->consumer = wakers.back().get();
      if (groups[g].pool)
        for (auto& port : r->outputs)
          for (EdgeQueue* q : port) q->producer = wakers.back().get();
    }
  }
  std::vector<std::thread> threads;
  for (size_t i = 0; i < plan.size(); ++i) {
    const Group& g = groups[plan[i].group];
    try {
      threads.emplace_back(worker_loop, std::cref(g), plan[i].tid,
                           std::ref(*wakers[plan[i].group]), std::ref(shared));
    } catch (const std::system_error& e) {
      // Out of threads (a process or memory limit): end the threads that started, cleanly.
      shared.fail(g.nodes.front()->gn.desc.name,
                  "cannot start thread " + std::to_string(i + 1) + " of " +
                      std::to_string(plan.size()) + " (" + e.what() +
                      "): the system's limit on threads or memory (ulimit -u, ulimit -v, "
                      "/proc/sys/kernel/threads-max) is reached; let nodes share threads "
                      "(the worker pool, `--workers N`, or `thread: NAME` in the graph file)");
      break;
    }
  }
  for (auto& t : threads) t.join();
  std::lock_guard<std::mutex> lock(shared.wakers_mutex);
  shared.wakers.clear();
}

}  // namespace tether::detail
