// Budget: the one termination token every long-running engine loop checks.
//
// It combines a caller-owned cancel flag (set from another thread: the editor's pause/cancel),
// an optional wall-clock deadline (a resource limit only: decisions never depend on time, so a
// run that finishes within its limits is a pure function of its inputs and seed), a counted
// work limit and a memory limit. `check()` is cheap enough to call once per expansion; it reads
// the clock only every 256 calls.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace asymov {

class Budget {
 public:
  enum class Stop { None, Time, Memory, Work, Cancelled };

  Budget() = default;

  void set_timeout(double seconds) {
    if (seconds > 0 && seconds < 1e9) {  // longer than ~30 years: no deadline at all
      has_deadline_ = true;
      deadline_ = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(seconds));
    }
  }
  void set_cancel_flag(const std::atomic<bool>* flag) { cancel_ = flag; }
  void set_memory_limit_bytes(std::uint64_t bytes) { memory_limit_ = bytes; }
  void set_work_limit(std::uint64_t units) { work_limit_ = units; }

  /// Records `units` of work and `bytes_in_use` (the caller's own accounting) and says whether
  /// to stop. Once a stop is reported it is sticky.
  Stop check(std::uint64_t units = 1, std::uint64_t bytes_in_use = 0) {
    if (stop_ != Stop::None) return stop_;
    work_ += units;
    if (work_ > work_limit_) return stop_ = Stop::Work;
    if (bytes_in_use > memory_limit_) return stop_ = Stop::Memory;
    if ((++calls_ & 255u) == 0) {
      if (cancel_ && cancel_->load(std::memory_order_relaxed)) return stop_ = Stop::Cancelled;
      if (has_deadline_ && std::chrono::steady_clock::now() >= deadline_) return stop_ = Stop::Time;
    }
    return Stop::None;
  }

  /// Like check() but reads the clock and the cancel flag now.
  Stop check_now() {
    if (stop_ != Stop::None) return stop_;
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) return stop_ = Stop::Cancelled;
    if (has_deadline_ && std::chrono::steady_clock::now() >= deadline_) return stop_ = Stop::Time;
    return Stop::None;
  }

  Stop stopped() const { return stop_; }
  /// Clears a Work stop and raises the work limit by `units` (used by anytime phases that
  /// give each phase its own share); time, memory and cancel stops stay.
  void grant_work(std::uint64_t units) {
    if (stop_ == Stop::Work) stop_ = Stop::None;
    work_limit_ = work_ + units;
  }
  void clear_work_limit() {
    if (stop_ == Stop::Work) stop_ = Stop::None;
    work_limit_ = std::numeric_limits<std::uint64_t>::max();
  }
  std::uint64_t work() const { return work_; }
  std::uint64_t memory_limit() const { return memory_limit_; }

 private:
  const std::atomic<bool>* cancel_ = nullptr;
  bool has_deadline_ = false;
  std::chrono::steady_clock::time_point deadline_{};
  std::uint64_t memory_limit_ = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t work_limit_ = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t work_ = 0;
  std::uint32_t calls_ = 0;
  Stop stop_ = Stop::None;
};

}  // namespace asymov
