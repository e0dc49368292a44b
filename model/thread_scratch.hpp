#pragma once
/// Scratch storage reused across calls on one thread, so a hot loop keeps its allocations;
/// a nested use on the same thread (a visitor that calls back in) gets a fresh value.

#include <optional>

namespace sortcheck::model {

/// Holds the thread's shared T for its lifetime, or a fresh T if that one is in use.
template <class T>
class ThreadScratch {
 public:
  ThreadScratch() {
    Shared& shared = shared_slot();
    if (shared.busy) {
      value_ = &own_.emplace();  // Built only when nested: constructing a T may cost.
    } else {
      shared.busy = true;
      value_ = &shared.value;
    }
  }
  ~ThreadScratch() {
    if (!own_) shared_slot().busy = false;
  }
  ThreadScratch(const ThreadScratch&) = delete;
  ThreadScratch& operator=(const ThreadScratch&) = delete;

  T& operator*() { return *value_; }
  T* operator->() { return value_; }

 private:
  struct Shared {
    T value{};
    bool busy = false;
  };
  static Shared& shared_slot() {
    thread_local Shared shared;
    return shared;
  }

  std::optional<T> own_;
  T* value_ = nullptr;
};

}  // namespace sortcheck::model
