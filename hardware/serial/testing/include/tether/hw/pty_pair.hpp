// A pseudo-terminal pair for driver tests (lib tether_serial_testing, tests only): the device
// simulator holds the master fd, the driver opens slave_path() as a real tty with SerialPort,
// so the tests exercise real termios I/O rather than a mock of the port.
#pragma once

#include <string>

namespace tether::hw {

class PtyPair {
 public:
  /// Opens /dev/ptmx (raw mode on the slave side); throws std::runtime_error on failure.
  PtyPair();
  ~PtyPair();
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  /// The master side; -1 after close_master().
  int master_fd() const { return master_; }
  /// The slave's device path, e.g. /dev/pts/7.
  const std::string& slave_path() const { return slave_path_; }
  /// Closes the master: the slave sees a hangup (the device "unplugged").
  void close_master();

 private:
  int master_ = -1;
  int slave_keepalive_ = -1;  // held open so the master does not read EIO before the driver opens
  std::string slave_path_;
};

}  // namespace tether::hw
