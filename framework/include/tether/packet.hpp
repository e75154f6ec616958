// Packet: an immutable, reference-counted message with its capture stamp and sequence number.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>

namespace tether {

/// Monotonic clock used for stamps and latency, in nanoseconds.
inline int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Names a message type. Specialised once per type with TETHER_MESSAGE_TYPE; types are
/// compared by name so that they match across separately built shared objects.
template <class T>
struct MessageTraits;

/// Wildcard port type: an input that takes any message, or an output whose type is that of
/// the input it forwards (see Spec::output_like).
struct Any {};

/// A payload-free message (ticks, benchmarks).
struct Empty {};

/// A message on an edge. Copying a Packet copies a pointer and bumps a reference count; the
/// payload itself is never copied and never changed after it is sent.
class Packet {
 public:
  Packet() = default;

  template <class T>
  static Packet of(std::shared_ptr<const T> value, int64_t stamp_ns, uint64_t seq = 0) {
    Packet p;
    p.data_ = std::move(value);
    p.type_ = MessageTraits<T>::name;
    p.stamp_ns = stamp_ns;
    p.seq = seq;
    return p;
  }

  /// Same payload with another stamp: no copy of the data.
  Packet restamped(int64_t stamp, uint64_t sequence) const {
    Packet p = *this;
    p.stamp_ns = stamp;
    p.seq = sequence;
    return p;
  }

  bool empty() const { return type_ == nullptr; }
  const char* type() const { return type_ ? type_ : ""; }
  const void* raw() const { return data_.get(); }
  long use_count() const { return data_.use_count(); }

  template <class T>
  bool is() const {
    return type_ && std::strcmp(type_, MessageTraits<T>::name) == 0;
  }

  /// The payload as T; throws std::logic_error naming both types on a mismatch.
  template <class T>
  std::shared_ptr<const T> as() const {
    if (empty()) return nullptr;
    if (!is<T>())
      throw std::logic_error(std::string("packet holds ") + type_ + ", asked for " +
                             MessageTraits<T>::name);
    return std::static_pointer_cast<const T>(data_);
  }

  int64_t stamp_ns = 0;  ///< capture time (steady clock, or the recorded clock on replay)
  uint64_t seq = 0;      ///< per-output sequence number, from 0
  /// Steady-clock time its data entered the graph: set by the runtime when a source sends
  /// it, carried by every message made from it downstream (0: not known). Sinks' end-to-end
  /// latency is measured from it, so it holds in simulated and replayed runs whose stamps
  /// are on another clock.
  int64_t origin_ns = 0;

 private:
  std::shared_ptr<const void> data_;
  const char* type_ = nullptr;
};

namespace detail {
/// Records a type's name and layout in the MessageRegistry when a shared object is loaded,
/// so that two structs under one name are refused at load (message_registry.hpp).
bool declare_message_layout(const char* name, std::size_t size, std::size_t align,
                            const char* cxx_type);
}  // namespace detail

}  // namespace tether

/// Declares the name of a message type; use at global scope, once per type.
#define TETHER_MESSAGE_TYPE(T, NAME)                                                     \
  template <>                                                                            \
  struct tether::MessageTraits<T> {                                                      \
    static constexpr const char* name = NAME;                                            \
    static inline const bool declared =                                                  \
        ::tether::detail::declare_message_layout(NAME, sizeof(T), alignof(T), typeid(T).name()); \
  };

TETHER_MESSAGE_TYPE(tether::Any, "*")
TETHER_MESSAGE_TYPE(tether::Empty, "Empty")
