#pragma once
// A request to stop long work early, made from another thread or from a
// signal handler (setting a lock-free atomic is async-signal-safe). Renders
// and solves look at it between tiles or iterations and return what they
// have done, marked partial, rather than failing.
#include <atomic>

namespace penumbra {

class CancelToken {
 public:
  void request() { requested_.store(true, std::memory_order_relaxed); }
  bool requested() const { return requested_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> requested_{false};
  static_assert(std::atomic<bool>::is_always_lock_free, "set from signal handlers");
};

}  // namespace penumbra
