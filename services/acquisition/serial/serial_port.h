#pragma once
// A tty or pseudo-terminal opened raw (termios: no echo, no line editing,
// no translation, 8N1) at a baud rate, read without blocking.
#include <cstddef>
#include <cstdint>
#include <string>

namespace magdot::acquisition::serial {

class SerialPort {
 public:
  // Throws Error naming the device when it cannot be opened or set raw, or
  // the baud rate is not one termios knows.
  SerialPort(const std::string& device, long baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  int fd() const { return fd_; }
  const std::string& device() const { return device_; }
  // Reads what is there: the bytes read, 0 for none yet, -1 when the device
  // has gone (the unit unplugged, the emulator ended; a hang-up with
  // nothing left to read is the caller's to see, from poll).
  long read_some(uint8_t* buf, std::size_t cap);

 private:
  std::string device_;
  int fd_ = -1;
};

}  // namespace magdot::acquisition::serial
