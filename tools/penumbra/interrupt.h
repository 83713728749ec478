#pragma once
// Ctrl-C (SIGINT) and SIGTERM during long work: the first one asks the work
// to stop (it then writes what it has, marked partial, and the program exits
// 130); a second one ends the program at once, as if nothing caught it.
#include "engine/cancel.h"

namespace penumbra::cli {

class InterruptScope {
 public:
  InterruptScope();   // catches SIGINT and SIGTERM
  ~InterruptScope();  // leaves them to their previous handlers
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  const CancelToken& token() const;
  /// Asks the work to stop as a signal would, for a reason of the caller's
  /// (a time limit); signalReceived() stays 0.
  void requestStop() const;
  /// Which signal asked, for the message; 0 when none did.
  static int signalReceived();
};

}  // namespace penumbra::cli
