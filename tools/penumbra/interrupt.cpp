#include "tools/penumbra/interrupt.h"

#include <csignal>

namespace penumbra::cli {
namespace {

CancelToken interrupted;
volatile std::sig_atomic_t received = 0;
struct sigaction previousInt{}, previousTerm{};

extern "C" void onInterrupt(int signal) {
  if (received != 0) {
    // The second request: no more waiting for the work to wind down.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  received = signal;
  interrupted.request();
}

}  // namespace

InterruptScope::InterruptScope() {
  struct sigaction action{};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previousInt);
  sigaction(SIGTERM, &action, &previousTerm);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previousInt, nullptr);
  sigaction(SIGTERM, &previousTerm, nullptr);
}

const CancelToken& InterruptScope::token() const { return interrupted; }

void InterruptScope::requestStop() const { interrupted.request(); }

int InterruptScope::signalReceived() { return int(received); }

}  // namespace penumbra::cli
