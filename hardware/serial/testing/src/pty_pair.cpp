#include "tether/hw/pty_pair.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace tether::hw {

PtyPair::PtyPair() {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) throw std::runtime_error(std::string("posix_openpt: ") + std::strerror(errno));
  char name[128];
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0 ||
      ::ptsname_r(master_, name, sizeof name) != 0) {
    const int err = errno;
    ::close(master_);
    throw std::runtime_error(std::string("pty setup: ") + std::strerror(err));
  }
  slave_path_ = name;
  // Raw before anyone opens it, so nothing the simulator sends is echoed or edited.
  slave_keepalive_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_keepalive_ < 0) {
    const int err = errno;
    ::close(master_);
    throw std::runtime_error("open " + slave_path_ + ": " + std::strerror(err));
  }
  termios tio{};
  ::tcgetattr(slave_keepalive_, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave_keepalive_, TCSANOW, &tio);
}

PtyPair::~PtyPair() {
  close_master();
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
}

void PtyPair::close_master() {
  if (master_ >= 0) ::close(master_);
  master_ = -1;
}

}  // namespace tether::hw
