#include "acquisition/serial/serial_port.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.h"

namespace magdot::acquisition::serial {

namespace {

speed_t speed_of(long baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    default: return B0;
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& device, long baud) : device_(device) {
  const speed_t speed = speed_of(baud);
  if (speed == B0)
    fail(device, 0, "--baud", std::to_string(baud) + " is not a rate termios sets (9600 … 2000000; the unit runs at 1000000)");
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail(device, 0, "--serial", std::string("cannot open: ") + std::strerror(errno));
  termios t{};
  if (!::isatty(fd_) || ::tcgetattr(fd_, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    fail(device, 0, "--serial", std::string("not a serial device: ") + std::strerror(e));
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    fail(device, 0, "--serial", std::string("cannot set raw mode: ") + std::strerror(e));
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

long SerialPort::read_some(uint8_t* buf, std::size_t cap) {
  const ssize_t n = ::read(fd_, buf, cap);
  if (n >= 0) return n;  // raw with VMIN 0: 0 is "nothing yet", not an end
  if (errno == EAGAIN || errno == EINTR) return 0;
  return -1;  // EIO: the other side of a pty closed, the device went away
}

}  // namespace magdot::acquisition::serial
