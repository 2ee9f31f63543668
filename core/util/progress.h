#pragma once
// Cancellation and progress reporting for long work (planning batches, generation, training).

#include <atomic>
#include <functional>
#include <string>

namespace ink {

/// Shared flag a caller sets to ask long work to stop at its next check.
class CancelToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  void reset() { cancelled_.store(false, std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

/// Progress callback: fraction in [0, 1] and a short description of the current step.
using ProgressFn = std::function<void(double fraction, const std::string& what)>;

}  // namespace ink
