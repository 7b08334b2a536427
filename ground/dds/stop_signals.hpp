// StopSignalsBlocked: while one lives, threads started by this thread block SIGINT and
// SIGTERM. Our ground programs stop on those signals by setting a flag that their main
// loop reads between waits on a socket or a queue. The kernel hands a signal sent to the
// process to any thread that does not block it, and Fast DDS starts several (events,
// receivers, discovery). Handled there, the signal leaves the main thread in its wait
// and working on: CI saw ground_link relay 4 more frames through its loop after SIGINT
// before it saw the flag. DdsLink creates its entities inside one; a program starts any
// thread of its own inside one too, and the stop signals interrupt the main thread only.
#pragma once

#include <pthread.h>

#include <csignal>

namespace pixelrig::ground {

class StopSignalsBlocked {
 public:
  StopSignalsBlocked() {
    sigemptyset(&signals_);
    sigaddset(&signals_, SIGINT);
    sigaddset(&signals_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals_, nullptr);
  }
  ~StopSignalsBlocked() { pthread_sigmask(SIG_UNBLOCK, &signals_, nullptr); }
  StopSignalsBlocked(const StopSignalsBlocked&) = delete;
  StopSignalsBlocked& operator=(const StopSignalsBlocked&) = delete;

 private:
  sigset_t signals_{};
};

}  // namespace pixelrig::ground
