#include "components/common/node/signals.h"

#include <signal.h>

#include <cerrno>
#include <cmath>
#include <ctime>

namespace mqa {

namespace {
sigset_t TerminationSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

void BlockTerminationSignals() {
  const sigset_t set = TerminationSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int WaitForTerminationSignal(double timeout_s) {
  const sigset_t set = TerminationSet();
  for (;;) {
    int signal_number = 0;
    if (timeout_s < 0) {
      if (sigwait(&set, &signal_number) == 0) return signal_number;
      continue;
    }
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(std::floor(timeout_s));
    ts.tv_nsec = static_cast<long>((timeout_s - std::floor(timeout_s)) * 1e9);
    const int rc = sigtimedwait(&set, nullptr, &ts);
    if (rc > 0) return rc;
    if (errno == EAGAIN) return 0;
    if (errno != EINTR) return 0;
  }
}

}  // namespace mqa
