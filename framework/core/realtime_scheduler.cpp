#include <algorithm>
#include <map>
#include <string>
#include <system_error>
#include <thread>

#include "ready_queue.hpp"
#include "schedulers.hpp"

namespace tether::detail {

PoolCounters& pool_counters() {
  static PoolCounters counters;
  return counters;
}

namespace {
std::atomic<int64_t> g_idle_timeout_ns{100'000'000};
}  // namespace

void set_pool_idle_timeout_ns(int64_t ns) { g_idle_timeout_ns.store(ns); }

std::vector<int> sink_distance(const Graph& graph) {
  std::vector<std::vector<int>> next(graph.nodes.size());
  for (const auto& e : graph.edges)
    if (!e.desc.delayed) next[e.from].push_back(e.to);
  std::vector<int> d(graph.nodes.size(), 0);
  for (auto it = graph.topo_order.rbegin(); it != graph.topo_order.rend(); ++it)
    for (int to : next[*it]) d[*it] = std::max(d[*it], d[to] + 1);
  return d;
}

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

// A thread of its own or a named thread: it looks at each of its few nodes on every change.
void thread_loop(const Group& g, Notifier& wake, RunShared& shared) {
  for (;;) {
    if (shared.abort.load(std::memory_order_relaxed)) return;
    uint32_t seen = wake.epoch();
    bool did = false, all_done = true;
    for (NodeRunner* r : g.nodes) {
      if (r->done) continue;
      did |= fire_owned(r, shared);
      if (!r->done) all_done = false;
    }
    if (all_done) return;
    if (!did) wake.wait(seen, shared.spin_ns, 100'000'000);
  }
}

// The worker pool. A node's queues call its Slot (a Wake) on every change that may let it
// fire: a message or an end of stream on an input, room on a blocking output. A node that can
// fire then goes on the ready queue, once, and the push wakes one idle worker; a worker takes
// the node nearest the sinks, fires it (a bounded batch) and puts it back if it can still fire.
// A node that cannot fire is never looked at, however many the pool holds.
//
// A node's state: Idle -> Queued (schedule(): it can fire) -> Running (a worker took it) ->
// Idle, or Rerun when a queue changed while it ran (the worker then looks again), or Done.
// Only the worker that took a node fires it, so process() never runs twice at once.
class WorkerPool final : public Wake {
 public:
  WorkerPool(const std::vector<NodeRunner*>& nodes, const Graph& graph, RunShared& shared)
      : shared_(shared), remaining_(nodes.size()) {
    const std::vector<int> rank = sink_distance(graph);
    std::vector<int> order(graph.nodes.size(), 0);
    for (size_t k = 0; k < graph.topo_order.size(); ++k)
      order[graph.topo_order[k]] = static_cast<int>(k);
    for (NodeRunner* r : nodes) {
      auto s = std::make_unique<Slot>();
      s->pool = this;
      s->r = r;
      s->item = {rank[r->index], order[r->index], static_cast<int>(slots_.size())};
      slots_.push_back(std::move(s));
    }
  }

  /// The queues of each node call its slot; its pushes never wait (it fires only with room).
  void connect() {
    for (auto& s : slots_) {
      s->r->may_block = false;
      for (EdgeQueue* q : s->r->inputs)
        if (q) q->consumer = s.get();
      for (auto& port : s->r->outputs)
        for (EdgeQueue* q : port) q->producer = s.get();
    }
  }

  /// Before the workers start: the nodes that can fire already (no trigger input connected).
  void queue_ready() {
    for (auto& s : slots_) schedule(*s);
  }

  void work(int tid) {
    ReadyQueue::Item item;
    for (;;) {
      const uint32_t seen = queue_.epoch();  // before the looks below: see ReadyQueue::wait
      if (shared_.abort.load(std::memory_order_seq_cst) ||
          remaining_.load(std::memory_order_seq_cst) == 0)
        return;
      if (queue_.try_pop(item)) {
        fire(*slots_[item.id], tid);
        continue;
      }
      queue_.wait(seen, shared_.spin_ns, g_idle_timeout_ns.load(std::memory_order_relaxed));
    }
  }

  /// A stop request or an abort (RunShared::wake_all): every worker looks again.
  void wake() override { queue_.wake_all(); }

  uint64_t wakes() const { return queue_.wakes(); }

 private:
  enum State : uint8_t { Idle, Queued, Running, Rerun, Done };

  struct Slot final : Wake {
    WorkerPool* pool = nullptr;
    NodeRunner* r = nullptr;
    ReadyQueue::Item item;
    std::atomic<uint8_t> state{Idle};
    void wake() override { pool->schedule(*this); }
  };

  static bool can_fire(const NodeRunner& r) { return r.outputs_have_room() && r.may_fire(); }

  // Called after a change to one of the node's queues, from the thread that made it.
  void schedule(Slot& s) {
    // Between the caller's change and its look at the node: of two producers of one join that
    // each push the last message of a set, at least one sees the other's (the store-buffer
    // case), so the set is never left unseen.
    std::atomic_thread_fence(std::memory_order_seq_cst);
    uint8_t st = s.state.load(std::memory_order_seq_cst);
    for (;;) {
      if (st == Idle) {
        if (!can_fire(*s.r)) return;  // whoever changes that next calls schedule() again
        if (s.state.compare_exchange_weak(st, Queued, std::memory_order_seq_cst)) {
          pool_counters().pushes.fetch_add(1, std::memory_order_relaxed);
          queue_.push(s.item);
          return;
        }
      } else if (st == Running) {
        if (s.state.compare_exchange_weak(st, Rerun, std::memory_order_seq_cst)) return;
      } else {
        return;  // Queued or Rerun: a worker will look; Done: never again
      }
    }
  }

  void fire(Slot& s, int tid) {
    pool_counters().pops.fetch_add(1, std::memory_order_relaxed);
    s.state.store(Running, std::memory_order_seq_cst);
    NodeRunner* r = s.r;
    r->thread = tid;
    for (;;) {
      bool batch_full = false;
      int fired = 0;
      for (; !shared_.abort.load(std::memory_order_relaxed) && r->outputs_have_room() &&
             r->try_fire();) {
        if (++fired == 64) {  // a bounded batch, so that a busy node does not keep a worker to itself
          batch_full = true;
          break;
        }
      }
      if (r->done) {
        s.state.store(Done, std::memory_order_seq_cst);
        if (remaining_.fetch_sub(1, std::memory_order_seq_cst) == 1) queue_.wake_all();
        return;
      }
      if (shared_.abort.load(std::memory_order_relaxed)) return;
      // While no other node waits, stay with this one a little: its producer is probably about
      // to send the next message, and going idle would queue it again for each one. Only after
      // a batch that fired: may_fire() may say yes where try_fire() finds nothing (a join whose
      // other input has ended), and that must not keep the worker here.
      if (!batch_full && fired > 0 && linger(s)) continue;
      uint8_t st = Running;
      if (!batch_full && s.state.compare_exchange_strong(st, Idle, std::memory_order_seq_cst))
        return;  // it found nothing more to do, and nothing changed since it looked
      // A queue changed while it ran, or its batch is over. With nothing else waiting, go on
      // here (the queue would hand it straight back); else back on the queue if it can still
      // fire, behind what is nearer the sinks.
      if (queue_.size() == 0 && can_fire(*r)) {
        s.state.store(Running, std::memory_order_seq_cst);
        continue;
      }
      s.state.store(Idle, std::memory_order_seq_cst);
      schedule(s);
      return;
    }
  }

  // Spins (yielding) up to the run's spin time while the ready queue is empty, for the node to
  // be able to fire again; false as soon as another node waits, or the time is up.
  bool linger(Slot& s) {
    const int64_t start = now_ns();
    for (int i = 0;; ++i) {
      if (can_fire(*s.r)) return true;
      if (queue_.size() > 0 || shared_.abort.load(std::memory_order_relaxed)) return false;
      if ((i & 63) == 63) {
        if (now_ns() - start > shared_.spin_ns) return false;
        sched_yield();
      }
    }
  }

  RunShared& shared_;
  std::vector<std::unique_ptr<Slot>> slots_;
  ReadyQueue queue_;
  std::atomic<size_t> remaining_;  ///< nodes not Done; the workers end at 0
};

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
    // No more workers than nodes: an extra one would only wait.
    pool.threads = std::max(1, std::min(n, static_cast<int>(pool.nodes.size())));
    pool.name = "pool";
    groups.push_back(std::move(pool));
  }
  return groups;
}

}  // namespace

void run_realtime(Runners& runners, RunShared& shared, const Graph& graph) {
  for (auto& r : runners) r->init_ports();  // may_fire() reads them from other threads
  const std::vector<Group> groups = make_groups(runners, shared.workers);
  std::vector<std::unique_ptr<Notifier>> notifiers(groups.size());
  std::unique_ptr<WorkerPool> pool;
  struct Thread {
    size_t group;
    int tid;
  };
  std::vector<Thread> plan;
  shared.thread_names.assign(1, "main");
  for (size_t g = 0; g < groups.size(); ++g) {
    Wake* waker = nullptr;
    if (groups[g].pool) {
      pool = std::make_unique<WorkerPool>(groups[g].nodes, graph, shared);
      waker = pool.get();
    } else {
      notifiers[g] = std::make_unique<Notifier>();
      waker = notifiers[g].get();
    }
    {
      std::lock_guard<std::mutex> lock(shared.wakers_mutex);
      shared.wakers.push_back(waker);
    }
    const int first_tid = static_cast<int>(shared.thread_names.size());
    for (int k = 0; k < groups[g].threads; ++k) {
      plan.push_back({g, first_tid + k});
      shared.thread_names.push_back(groups[g].pool ? "pool " + std::to_string(k + 1)
                                                   : groups[g].name);
    }
    for (NodeRunner* r : groups[g].nodes) {
      r->thread = first_tid;
      if (!groups[g].pool)
        for (EdgeQueue* q : r->inputs)
          if (q) q->consumer = waker;
    }
  }
  if (pool) {
    pool->connect();
    pool->queue_ready();
  }
  std::vector<std::thread> threads;
  for (size_t i = 0; i < plan.size(); ++i) {
    const Group& g = groups[plan[i].group];
    try {
      if (g.pool)
        threads.emplace_back([&pool, tid = plan[i].tid] { pool->work(tid); });
      else
        threads.emplace_back(thread_loop, std::cref(g), std::ref(*notifiers[plan[i].group]),
                             std::ref(shared));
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
  if (pool) pool_counters().wakes.fetch_add(pool->wakes(), std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(shared.wakers_mutex);
  shared.wakers.clear();
  // The queues outlive this call (statistics): nothing may call into the pool now.
  for (auto& r : runners)
    for (EdgeQueue* q : r->inputs)
      if (q) q->consumer = nullptr;
  for (auto& r : runners)
    for (auto& port : r->outputs)
      for (EdgeQueue* q : port) q->producer = nullptr;
}

}  // namespace tether::detail
