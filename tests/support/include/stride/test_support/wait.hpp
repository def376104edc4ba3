// Polling waits for the tests that watch another thread or process (a DDS reader, a service).
#pragma once

#include <chrono>
#include <mutex>
#include <thread>

namespace stride::test_support {

/// Waits until pred() holds or `deadline` passes, polling every `poll`; returns pred()'s last
/// value.
template <class Pred>
bool waitUntil(Pred pred, std::chrono::steady_clock::time_point deadline,
               std::chrono::milliseconds poll = std::chrono::milliseconds(1)) {
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(poll);
  }
  return true;
}

/// Waits until pred() holds or `timeout` has passed. The default is generous because a loaded
/// 2-core CI machine can stall a process for hundreds of ms; when the awaited thing behaves, the
/// wait ends as soon as the condition holds.
template <class Pred>
bool waitUntil(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000),
               std::chrono::milliseconds poll = std::chrono::milliseconds(1)) {
  return waitUntil(pred, std::chrono::steady_clock::now() + timeout, poll);
}

/// The same, with pred() evaluated under `mutex` (the data it reads is written by callbacks).
template <class Pred>
bool waitUntil(std::mutex& mutex, Pred pred,
               std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  return waitUntil(
      [&] {
        std::lock_guard lock(mutex);
        return pred();
      },
      timeout);
}

}  // namespace stride::test_support
