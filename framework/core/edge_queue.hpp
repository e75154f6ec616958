// EdgeQueue: the queue behind one edge, with the edge's policy and depth. One producer thread
// (the upstream node) and one consumer thread (the downstream node).
#pragma once

#include <atomic>
#include <mutex>
#include <vector>

#include "notifier.hpp"
#include "tether/graph.hpp"

namespace tether::detail {

class EdgeQueue {
 public:
  /// `bounded` false: lossless and unlimited (deterministic scheduler).
  EdgeQueue(QueuePolicy policy, size_t depth, bool bounded);

  /// Producer side. Block policy waits for room unless `abort` becomes true; with `may_block`
  /// false (a pool worker, which checked for room before firing) it goes over the depth
  /// instead, so a burst never holds a worker that the consumer may need.
  void push(Packet p, const std::atomic<bool>& abort, bool may_block = true);
  void close();  ///< end of stream from the producer
  /// The consumer has ended and will never read again: what is queued and what comes is
  /// dropped, and a producer waiting for room goes on.
  void abandon();
  void wake_producer() { space_.notify(); }
  /// The consumer has abandoned the queue (any thread).
  bool abandoned() const { return abandoned_.load(std::memory_order_relaxed); }

  /// Consumer side.
  bool peek(Packet& out);  ///< copies the head, false when empty
  bool pop(Packet& out);
  void pop_discard(bool count_as_drop);
  bool drained();  ///< closed and empty: nothing will ever arrive
  /// The producer has closed it (readable from any thread: the pool's readiness check).
  bool closed() const { return closed_.load(std::memory_order_seq_cst); }

  /// Readable from any thread (the supervisor's watchdog), without the queue's lock.
  size_t size() const { return depth_.load(std::memory_order_relaxed); }
  size_t capacity() const { return capacity_.load(std::memory_order_relaxed); }
  /// A producer would wait here: a bounded Block queue at its depth.
  bool full() const {
    return blocks_ && size() >= limit_ && !abandoned_.load(std::memory_order_relaxed);
  }

  Wake* producer = nullptr;  ///< a pool producer's entry, woken when room appears
  Wake* consumer = nullptr;  ///< woken on push and close
  std::atomic<int64_t> blocked_since{0};  ///< producer waiting for room since (0: not)
  std::atomic<uint64_t> delivered{0}, dropped{0};
  size_t max_depth = 0;

 private:
  void grow();
  std::mutex m_;
  std::vector<Packet> ring_;
  size_t head_ = 0, count_ = 0;
  size_t cap_;    ///< ring size
  size_t limit_;  ///< the edge's depth (1 for keep-latest); unbounded queues grow past it
  QueuePolicy policy_;
  bool bounded_;
  bool blocks_;
  std::atomic<bool> closed_{false};
  std::atomic<bool> abandoned_{false};
  std::atomic<size_t> depth_{0}, capacity_{0};  ///< copies of count_ and limit_ for other threads
  Notifier space_;  ///< producer waits here for room
};

}  // namespace tether::detail
