// A device simulator on a thread against a pty master (lib tether_serial_testing, tests only).
// Subclass it, implement on_bytes() (called with each chunk the driver wrote, on the simulator's
// thread) and answer with send(); on_tick() runs every tick_ms for devices that move or talk on
// their own. Switches common to every device: stop answering (bytes are read and dropped),
// garble (every byte sent is flipped) and disconnect (master closed, the driver sees a hangup).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tether/hw/pty_pair.hpp"

namespace tether::hw {

class DeviceSimulator {
 public:
  DeviceSimulator();
  virtual ~DeviceSimulator();  // subclasses must call stop() in their destructor
  DeviceSimulator(const DeviceSimulator&) = delete;
  DeviceSimulator& operator=(const DeviceSimulator&) = delete;

  /// The path the driver opens.
  const std::string& device_path() const { return pty_.slave_path(); }

  /// Starts the simulator thread (call once the subclass is constructed).
  void start(int tick_ms = 10);
  /// Stops and joins the thread (idempotent).
  void stop();

  /// Reads and drops what the driver writes, answers nothing (a device switched off).
  void set_silent(bool silent) { silent_ = silent; }
  /// Every byte sent is flipped (XOR 0xFF) before it goes out: line noise, wrong baud rate.
  void set_garble(bool garble) { garble_ = garble; }
  /// Closes the master: the driver's next read sees a hangup (the cable pulled).
  void disconnect();

  /// Every byte the driver has written so far (for "the right bytes out" checks).
  std::vector<uint8_t> received() const;
  void clear_received();

 protected:
  /// A chunk the driver wrote (not called while silent).
  virtual void on_bytes(const uint8_t* data, size_t n) = 0;
  /// Called about every tick_ms with the seconds since the last call.
  virtual void on_tick(double dt_s) {}
  /// Writes to the driver (garbled if set_garble); dropped while silent or disconnected.
  void send(const std::vector<uint8_t>& bytes);

  /// Held while on_bytes/on_tick run; subclasses take it to read their state from tests.
  mutable std::mutex state_mutex_;

 private:
  void loop(int tick_ms);

  PtyPair pty_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> silent_{false};
  std::atomic<bool> garble_{false};
  std::atomic<bool> disconnected_{false};
  mutable std::mutex io_mutex_;  // guards the master fd against disconnect() and received_
  std::vector<uint8_t> received_;
};

}  // namespace tether::hw
