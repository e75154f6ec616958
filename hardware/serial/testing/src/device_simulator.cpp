#include "tether/hw/device_simulator.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

namespace tether::hw {

DeviceSimulator::DeviceSimulator() = default;

DeviceSimulator::~DeviceSimulator() { stop(); }

void DeviceSimulator::start(int tick_ms) {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this, tick_ms] { loop(tick_ms); });
}

void DeviceSimulator::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void DeviceSimulator::disconnect() {
  std::lock_guard<std::mutex> lock(io_mutex_);
  disconnected_ = true;
  pty_.close_master();
}

std::vector<uint8_t> DeviceSimulator::received() const {
  std::lock_guard<std::mutex> lock(io_mutex_);
  return received_;
}

void DeviceSimulator::clear_received() {
  std::lock_guard<std::mutex> lock(io_mutex_);
  received_.clear();
}

void DeviceSimulator::send(const std::vector<uint8_t>& bytes) {
  if (silent_) return;
  std::vector<uint8_t> out = bytes;
  if (garble_)
    for (auto& b : out) b ^= 0xFF;
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (disconnected_) return;
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t w = ::write(pty_.master_fd(), out.data() + done, out.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;  // the driver side is gone: a real device would not notice either
    done += static_cast<size_t>(w);
  }
}

void DeviceSimulator::loop(int tick_ms) {
  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  uint8_t buf[512];
  while (running_) {
    int fd;
    {
      std::lock_guard<std::mutex> lock(io_mutex_);
      fd = disconnected_ ? -1 : pty_.master_fd();
    }
    if (fd < 0) {
      ::usleep(static_cast<useconds_t>(tick_ms) * 1000);
    } else {
      pollfd p{fd, POLLIN, 0};
      const int r = ::poll(&p, 1, tick_ms);
      if (r > 0 && (p.revents & POLLIN)) {
        ssize_t got = -1;
        {
          std::lock_guard<std::mutex> lock(io_mutex_);
          if (!disconnected_) {
            got = ::read(fd, buf, sizeof buf);
            if (got > 0) received_.insert(received_.end(), buf, buf + got);
          }
        }
        if (got > 0 && !silent_) {
          std::lock_guard<std::mutex> lock(state_mutex_);
          on_bytes(buf, static_cast<size_t>(got));
        }
      } else if (r > 0) {
        // POLLHUP with no data: no slave open right now (the driver closed it); wait for one.
        ::usleep(static_cast<useconds_t>(tick_ms) * 1000);
      }
    }
    const auto now = clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    if (dt * 1000.0 >= tick_ms) {
      last = now;
      std::lock_guard<std::mutex> lock(state_mutex_);
      on_tick(dt);
    }
  }
}

}  // namespace tether::hw
