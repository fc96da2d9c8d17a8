#include "components/ur_driver/core/tcp_client.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mqa::ur_driver {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// Connects a non-blocking socket within timeout_ms; returns the fd or -1 with *error set.
int ConnectWithTimeout(const addrinfo* ai, int timeout_ms, std::string* error) {
  const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
  if (fd < 0) {
    *error = Errno("socket");
    return -1;
  }
  const int flags = ::fcntl(fd, F_GETFL, 0);
  ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  int rc = ::connect(fd, ai->ai_addr, ai->ai_addrlen);
  if (rc != 0 && errno != EINPROGRESS) {
    *error = Errno("connect");
    ::close(fd);
    return -1;
  }
  if (rc != 0) {
    pollfd p{fd, POLLOUT, 0};
    rc = ::poll(&p, 1, timeout_ms);
    if (rc == 0) {
      *error = "connect: timed out after " + std::to_string(timeout_ms) + " ms";
      ::close(fd);
      return -1;
    }
    int err = 0;
    socklen_t len = sizeof(err);
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (rc < 0 || err != 0) {
      errno = rc < 0 ? errno : err;
      *error = Errno("connect");
      ::close(fd);
      return -1;
    }
  }
  return fd;
}

}  // namespace

TcpSendResult TcpSendAll(const std::string& host, int port, const std::string& payload,
                         int connect_timeout_ms, int send_timeout_ms) {
  TcpSendResult out;
  if (port <= 0 || port > 65535) {
    out.error = "port " + std::to_string(port) + " outside 1..65535";
    return out;
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int gai = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res);
  if (gai != 0 || res == nullptr) {
    out.error = "resolve '" + host + "': " + ::gai_strerror(gai);
    return out;
  }
  int fd = -1;
  std::string error;
  for (const addrinfo* ai = res; ai != nullptr && fd < 0; ai = ai->ai_next) {
    fd = ConnectWithTimeout(ai, connect_timeout_ms, &error);
  }
  ::freeaddrinfo(res);
  if (fd < 0) {
    out.error = host + ":" + std::to_string(port) + ": " + error;
    return out;
  }
  size_t sent = 0;
  while (sent < payload.size()) {
    pollfd p{fd, POLLOUT, 0};
    const int rc = ::poll(&p, 1, send_timeout_ms);
    if (rc == 0) {
      out.error = "send: timed out after " + std::to_string(send_timeout_ms) + " ms";
      break;
    }
    if (rc < 0) {
      if (errno == EINTR) continue;
      out.error = Errno("poll");
      break;
    }
    const ssize_t n = ::send(fd, payload.data() + sent, payload.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      out.error = Errno("send");
      break;
    }
    sent += static_cast<size_t>(n);
  }
  ::shutdown(fd, SHUT_WR);
  ::close(fd);
  out.ok = sent == payload.size() && out.error.empty();
  return out;
}

}  // namespace mqa::ur_driver
