#include "node_runner.hpp"

#include <algorithm>
#include <stdexcept>

namespace tether::detail {

void RunShared::fail(const std::string& node, const std::string& what) {
  {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (error.empty()) {
      failed_node = node;
      error = "node '" + node + "' failed: " + what;
    }
  }
  abort.store(true);
  stopping.store(true);
  wake_all();
}

void RunShared::wake_all() {
  stop_wake.notify();
  std::lock_guard<std::mutex> lock(wakers_mutex);
  for (Wake* w : wakers) w->wake();
  if (abort.load())
    for (EdgeQueue* q : queues) q->wake_producer();
}

NodeRunner::NodeRunner(GraphNode& node, Spec& sp, RunShared& s)
    : gn(node),
      shared(s),
      inputs(sp.inputs().size(), nullptr),
      outputs(sp.outputs().size()),
      spec(sp),
      ctx_(node.desc.name, this, sp.inputs().size(), sp.outputs().size(), s.deterministic),
      current_(node.params),
      latest_(sp.inputs().size()) {
  // A node whose inputs are all latest() (feedback from downstream, such as a simulator's or a
  // driver's commands) fires on its own like a source; each firing sees the newest values.
  is_source = std::all_of(sp.inputs().begin(), sp.inputs().end(),
                          [](const auto& in) { return in.mode == InputMode::Latest; });
  measure_latency = sp.outputs().empty() && !s.deterministic;
}

void NodeRunner::queue_change(const std::string& param, ParamValue value) {
  std::lock_guard<std::mutex> lock(param_mutex_);
  pending_.emplace_back(param, std::move(value));
  has_pending_.store(true, std::memory_order_release);
}

void NodeRunner::apply_pending() {
  std::vector<std::pair<std::string, ParamValue>> changes;
  {
    std::lock_guard<std::mutex> lock(param_mutex_);
    changes.swap(pending_);
    has_pending_.store(false, std::memory_order_release);
  }
  if (changes.empty()) return;
  std::vector<const ParamSpec*> changed;
  for (auto& [name, value] : changes) {
    const ParamSpec* ps = spec.find_param(name);
    if (!ps) continue;  // checked against the declaration when queued
    if (ps->bind) ps->bind(value);
    {
      std::lock_guard<std::mutex> lock(param_mutex_);
      current_.set(name, value);
    }
    if (std::find(changed.begin(), changed.end(), ps) == changed.end()) changed.push_back(ps);
  }
  for (const ParamSpec* ps : changed) {
    try {
      if (ps->on_change) ps->on_change();
    } catch (const std::exception& e) {
      shared.fail(gn.desc.name, "changing parameter '" + ps->name + "': " + e.what());
      return;
    }
    if (on_applied) {
      ParamValue v;
      {
        std::lock_guard<std::mutex> lock(param_mutex_);
        v = current_.raw(ps->name);
      }
      on_applied(gn.desc.name, ps->name, v);
    }
  }
}

std::vector<ParamState> NodeRunner::current_params() const {
  std::vector<ParamState> out;
  std::lock_guard<std::mutex> lock(param_mutex_);
  for (const auto& ps : spec.params()) out.push_back({ps, current_.raw(ps.name)});
  return out;
}

void NodeRunner::emit(int output, Packet p) {
  // A source's message enters the graph now; any other node's descends from its firing's.
  if (p.origin_ns == 0) p.origin_ns = is_source ? now_ns() : origin_ns_;
  if (tapped && tapped[output].load(std::memory_order_relaxed)) (*tap)(index, output, p);
  auto& queues = outputs[output];
  for (size_t i = 0; i + 1 < queues.size(); ++i) queues[i]->push(p, shared.abort, may_block);
  if (!queues.empty()) queues.back()->push(std::move(p), shared.abort, may_block);
}

bool NodeRunner::outputs_have_room() const {
  for (const auto& port : outputs)
    for (const EdgeQueue* q : port)
      if (q->full()) return false;
  return true;
}

void NodeRunner::sleep_until(int64_t t) {
  for (;;) {
    uint32_t seen = shared.stop_wake.epoch();
    int64_t left = t - now_ns();
    if (left <= 0 || stopping()) return;
    shared.stop_wake.wait(seen, 0, left);
  }
}

void NodeRunner::finish() {
  if (done.exchange(true)) return;
  for (EdgeQueue* q : inputs)
    if (q) q->abandon();
  for (auto& port : outputs)
    for (EdgeQueue* q : port) q->close();
}

void NodeRunner::run_process() {
  // Real-time runs take changes between two calls; deterministic ones at a round boundary.
  if (!shared.deterministic && has_pending()) {
    apply_pending();
    if (shared.abort.load()) return;
  }
  int64_t t0 = now_ns();
  // From the steady-clock time the source sent it, not from its stamp: replayed and simulated
  // stamps are on a clock of their own.
  if (measure_latency && origin_ns_ != 0 && t0 >= origin_ns_) {
    std::lock_guard<std::mutex> lock(stats_mutex);
    latency.add(t0 - origin_ns_);
  }
  busy_since.store(t0, std::memory_order_relaxed);
  try {
    gn.node->process(ctx_);
  } catch (const std::exception& e) {
    shared.fail(gn.desc.name, e.what());
  } catch (...) {
    shared.fail(gn.desc.name, "unknown exception");
  }
  int64_t t1 = now_ns();
  busy_since.store(0, std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(stats_mutex);
    durations.add(t1 - t0);
  }
  if (shared.tracing && shared.trace_count.fetch_add(1, std::memory_order_relaxed) < shared.trace_limit)
    trace.push_back({t0, t1 - t0, thread});
  for (int p : trigger_ports_) ctx_.in_[p] = Packet();  // release the payloads now
}

void NodeRunner::fire_source() {
  if (stopping()) {
    finish();
    return;
  }
  ctx_.set_stamp(now_ns());
  Packet x;
  bool connected = false, all_ended = true;
  for (size_t p = 0; p < inputs.size(); ++p) {
    if (!inputs[p]) continue;
    connected = true;
    while (inputs[p]->pop(x)) latest_[p] = std::move(x);
    all_ended = all_ended && inputs[p]->drained();
    ctx_.in_[p] = latest_[p];
  }
  // A driver whose command streams have all ended (their producers finished) is done too.
  if (connected && all_ended) {
    finish();
    return;
  }
  // So is a source whose every reader has ended: nothing it sends would be read (a DDS
  // subscriber of a graph split across machines, once the nodes it feeds are done).
  bool read = false, any_output = false;
  for (const auto& port : outputs)
    for (const EdgeQueue* q : port) {
      any_output = true;
      read = read || !q->abandoned();
    }
  if (any_output && !read) {
    finish();
    return;
  }
  run_process();
  if (ctx_.finished()) finish();
}

void NodeRunner::init_ports() {
  if (ports_ready_) return;
  ports_ready_ = true;
  for (size_t p = 0; p < inputs.size(); ++p) {
    if (!inputs[p]) continue;
    if (spec.inputs()[p].mode == InputMode::Latest) latest_ports_.push_back(static_cast<int>(p));
    else trigger_ports_.push_back(static_cast<int>(p));
  }
  heads_.resize(inputs.size());
}

bool NodeRunner::may_fire() const {
  if (done.load(std::memory_order_relaxed)) return false;
  if (trigger_ports_.empty()) return true;  // no trigger input connected: it ends at once
  // The end of a stream first: a closed queue's size is then final.
  if (trigger_ports_.size() == 1 || spec.sync_policy() == SyncPolicy::Any) {
    bool any = false, all_drained = true;
    for (int p : trigger_ports_) {
      const EdgeQueue* q = inputs[p];
      const bool closed = q->closed();
      const bool has = q->size() > 0;
      any |= has;
      all_drained &= closed && !has;
    }
    return any || all_drained;
  }
  // Exact / approximate, as collect() looks: a complete set, or the first empty input has ended.
  for (int p : trigger_ports_) {
    const EdgeQueue* q = inputs[p];
    const bool closed = q->closed();
    if (q->size() == 0) return closed;
  }
  return true;
}

NodeRunner::Inputs NodeRunner::collect() {
  init_ports();
  auto& in = ctx_.in_;
  Packet x;
  for (int p : latest_ports_)
    while (inputs[p]->pop(x)) latest_[p] = std::move(x);

  if (trigger_ports_.empty()) {  // optional trigger inputs left unconnected: never runs
    return Inputs::Ended;
  }
  if (trigger_ports_.size() == 1) {
    EdgeQueue* q = inputs[trigger_ports_[0]];
    if (!q->pop(in[trigger_ports_[0]])) {
      return q->drained() ? Inputs::Ended : Inputs::Waiting;
    }
    ctx_.set_stamp(in[trigger_ports_[0]].stamp_ns);
    origin_ns_ = in[trigger_ports_[0]].origin_ns;
  } else if (spec.sync_policy() == SyncPolicy::Any) {
    int best = -1;
    bool all_drained = true;
    for (int p : trigger_ports_) {
      if (inputs[p]->peek(heads_[p])) {
        all_drained = false;
        if (best < 0 || heads_[p].stamp_ns < heads_[best].stamp_ns) best = p;
      } else if (!inputs[p]->drained()) {
        all_drained = false;
      }
    }
    if (best < 0) {
      return all_drained ? Inputs::Ended : Inputs::Waiting;
    }
    inputs[best]->pop(in[best]);
    ctx_.set_stamp(in[best].stamp_ns);
    origin_ns_ = in[best].origin_ns;
  } else {
    // Exact / approximate: drop heads too old to ever match the newest head.
    const int64_t tol = spec.sync_policy() == SyncPolicy::Exact ? 0 : spec.sync_tolerance_ns();
    for (;;) {
      int64_t tmax = INT64_MIN;
      for (int p : trigger_ports_) {
        if (!inputs[p]->peek(heads_[p])) {
          // A drained input means no set can be complete again.
          return inputs[p]->drained() ? Inputs::Ended : Inputs::Waiting;
        }
        tmax = std::max(tmax, heads_[p].stamp_ns);
      }
      bool dropped = false;
      for (int p : trigger_ports_) {
        if (heads_[p].stamp_ns < tmax - tol) {
          inputs[p]->pop_discard(true);
          dropped = true;
        }
      }
      if (dropped) continue;
      origin_ns_ = 0;  // the set is as old as its oldest message
      for (int p : trigger_ports_) {
        inputs[p]->pop(in[p]);
        const int64_t o = in[p].origin_ns;
        if (o != 0 && (origin_ns_ == 0 || o < origin_ns_)) origin_ns_ = o;
      }
      ctx_.set_stamp(tmax);
      break;
    }
  }
  for (int p : latest_ports_) in[p] = latest_[p];
  return Inputs::Ready;
}

bool NodeRunner::try_fire() {
  if (done) return false;
  switch (collect()) {
    case Inputs::Ready:
      run_process();
      return true;
    case Inputs::Ended:
      finish();
      return false;
    case Inputs::Waiting:
      break;
  }
  return false;
}

}  // namespace tether::detail

namespace tether {

void Context::emit(int output, Packet p) { runner_->emit(output, std::move(p)); }
bool Context::stopping() const { return runner_->stopping(); }
void Context::count(const std::string& what, uint64_t n) {
  std::lock_guard<std::mutex> lock(runner_->stats_mutex);
  runner_->counters[what] += n;
}
void Context::sleep_until(int64_t steady_ns) {
  if (!deterministic_) runner_->sleep_until(steady_ns);
}

}  // namespace tether
