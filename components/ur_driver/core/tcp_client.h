#pragma once
// A small blocking POSIX TCP client with timeouts: connect, send everything, close.
// Never throws and never raises SIGPIPE; failures come back as a message.

#include <string>

namespace mqa::ur_driver {

struct TcpSendResult {
  bool ok = false;
  std::string error;  // what failed (resolve / connect / send / timeout), empty when ok
};

// Sends `payload` to host:port (numeric IPv4/IPv6 or a name). Timeouts in milliseconds.
TcpSendResult TcpSendAll(const std::string& host, int port, const std::string& payload,
                         int connect_timeout_ms, int send_timeout_ms);

}  // namespace mqa::ur_driver
