#include "serial_tty.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace radavoid::tools {
namespace {

speed_t speed_of(unsigned long baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      return B0;
  }
}

}  // namespace

bool is_supported_baud(unsigned long baud) {
  return speed_of(baud) != B0;
}

int open_serial(const std::string& path, unsigned long baud, std::string& error, bool read_write) {
  if (!is_supported_baud(baud)) {
    error = "baud rate " + std::to_string(baud) + " is not supported";
    return -1;
  }
  const int fd = ::open(path.c_str(), (read_write ? O_RDWR : O_RDONLY) | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": " + std::strerror(errno);
    return -1;
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    error = path + ": not a serial device (" + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 1;  // read() returns after 100 ms without data
  ::cfsetispeed(&t, speed_of(baud));
  ::cfsetospeed(&t, speed_of(baud));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    error = path + ": cannot configure (" + std::strerror(errno) + ")";
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace radavoid::tools
