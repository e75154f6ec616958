#include "edge_queue.hpp"

namespace tether::detail {

namespace {
/// Unbounded queues belong to the one-thread deterministic scheduler: no lock needed there.
class Guard {
 public:
  Guard(std::mutex& m, bool lock) : m_(lock ? &m : nullptr) {
    if (m_) m_->lock();
  }
  ~Guard() {
    if (m_) m_->unlock();
  }
  Guard(const Guard&) = delete;
  Guard& operator=(const Guard&) = delete;

 private:
  std::mutex* m_;
};
}  // namespace

EdgeQueue::EdgeQueue(QueuePolicy policy, size_t depth, bool bounded)
    : cap_(policy == QueuePolicy::KeepLatest ? 1 : depth),
      policy_(policy),
      bounded_(bounded),
      blocks_(bounded && policy == QueuePolicy::Block) {
  // Unbounded queues are lossless whatever the policy, except keep-latest, which is a value.
  if (!bounded_ && policy_ != QueuePolicy::KeepLatest) cap_ = 16;
  limit_ = cap_;
  ring_.resize(cap_);
  capacity_.store(limit_, std::memory_order_relaxed);
}

void EdgeQueue::grow() {
  std::vector<Packet> bigger(ring_.size() * 2);
  for (size_t i = 0; i < count_; ++i) bigger[i] = std::move(ring_[(head_ + i) % ring_.size()]);
  ring_.swap(bigger);
  head_ = 0;
  cap_ = ring_.size();
  if (!bounded_) {
    limit_ = cap_;
    capacity_.store(limit_, std::memory_order_relaxed);
  }
}

void EdgeQueue::push(Packet p, const std::atomic<bool>& abort, bool may_block) {
  for (;;) {
    uint32_t seen = space_.epoch();
    {
      Guard lock(m_, bounded_);
      if (abandoned_.load(std::memory_order_relaxed)) {
        dropped.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      bool over = false;  // room past the depth: lossless unbounded queues, pool producers
      if (count_ >= limit_) {
        if (policy_ == QueuePolicy::KeepLatest || (bounded_ && policy_ == QueuePolicy::DropOldest)) {
          ring_[head_] = Packet();
          head_ = (head_ + 1) % cap_;
          --count_;
          depth_.store(count_, std::memory_order_relaxed);
          dropped.fetch_add(1, std::memory_order_relaxed);
        } else if (!bounded_ || !may_block) {
          over = true;
        }
      }
      if (count_ < limit_ || over) {
        if (count_ == cap_) grow();
        ring_[(head_ + count_) % cap_] = std::move(p);
        ++count_;
        depth_.store(count_, std::memory_order_relaxed);
        if (count_ > max_depth) max_depth = count_;
        delivered.fetch_add(1, std::memory_order_relaxed);
        break;
      }
    }
    // Block policy and full: wait for the consumer, but never past an abort.
    if (abort.load(std::memory_order_relaxed)) return;
    if (blocked_since.load(std::memory_order_relaxed) == 0) blocked_since.store(now_ns());
    space_.wait(seen, 20'000, 50'000'000);
  }
  blocked_since.store(0, std::memory_order_relaxed);
  if (consumer) consumer->wake();
}

void EdgeQueue::close() {
  {
    Guard lock(m_, bounded_);
    closed_.store(true, std::memory_order_seq_cst);
  }
  if (consumer) consumer->wake();
}

void EdgeQueue::abandon() {
  {
    Guard lock(m_, bounded_);
    abandoned_.store(true, std::memory_order_relaxed);
    for (size_t i = 0; i < count_; ++i) ring_[(head_ + i) % cap_] = Packet();
    dropped.fetch_add(count_, std::memory_order_relaxed);
    head_ = count_ = 0;
    depth_.store(0, std::memory_order_relaxed);
  }
  space_.notify();
  if (producer) producer->wake();
}

bool EdgeQueue::peek(Packet& out) {
  Guard lock(m_, bounded_);
  if (count_ == 0) return false;
  out = ring_[head_];
  return true;
}

bool EdgeQueue::pop(Packet& out) {
  bool was_full;
  {
    Guard lock(m_, bounded_);
    if (count_ == 0) return false;
    was_full = count_ >= limit_;
    out = std::move(ring_[head_]);
    head_ = (head_ + 1) % cap_;
    --count_;
    depth_.store(count_, std::memory_order_relaxed);
  }
  // Only a blocking producer waits (on a thread or in the pool), and only on a full queue:
  // the pop that makes room wakes it, the others would wake nobody.
  if (blocks_ && was_full) {
    space_.notify();
    if (producer) producer->wake();
  }
  return true;
}

void EdgeQueue::pop_discard(bool count_as_drop) {
  Packet p;
  if (pop(p) && count_as_drop) dropped.fetch_add(1, std::memory_order_relaxed);
}

bool EdgeQueue::drained() {
  Guard lock(m_, bounded_);
  return closed_.load(std::memory_order_relaxed) && count_ == 0;
}


}  // namespace tether::detail
