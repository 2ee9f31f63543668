#include "core/learning/torch_impl/block_cache.h"

#include <c10/core/CPUAllocator.h>

#include <cstdlib>
#include <list>
#include <map>
#include <mutex>
#include <unordered_map>

namespace ink::torch_impl {
namespace {

/// Torch's CPU allocator with a cache of freed blocks by exact size. A training step allocates
/// the same few hundred tensors (up to 30 MB each at the paper's size) every iteration; through
/// glibc most are fresh mmap'd or trimmed heap pages that the kernel faults in and zeroes again
/// on every step (docs/learning.md: a third of the step's CPU time). Idle blocks are kept up to
/// kMaxIdle bytes, the least recently freed going back to malloc first.
class BlockCache final : public c10::Allocator {
 public:
  static void install() {
    static std::once_flag once;
    std::call_once(once, [] { c10::SetCPUAllocator(new BlockCache, /*priority=*/1); });
  }
  c10::DataPtr allocate(std::size_t n) const override {
    void* p = n ? take(n) : nullptr;
    return {p, p, &release, c10::Device(c10::DeviceType::CPU)};
  }
  c10::DeleterFnPtr raw_deleter() const override { return &release; }

 private:
  static constexpr std::size_t kMaxIdle = std::size_t(2) << 30;
  using Idle = std::list<std::pair<std::size_t, void*>>;  // oldest first
  struct State {
    std::mutex mutex;
    std::unordered_map<void*, std::size_t> live;
    Idle idle;
    std::unordered_multimap<std::size_t, Idle::iterator> by_size;
    std::size_t idle_bytes = 0;
  };
  static State& state() {
    static State* s = new State;  // outlives every tensor (never destroyed)
    return *s;
  }
  static void* take(std::size_t n) {
    State& s = state();
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      const auto it = s.by_size.find(n);
      if (it != s.by_size.end()) {
        void* p = it->second->second;
        s.idle.erase(it->second);
        s.by_size.erase(it);
        s.idle_bytes -= n;
        s.live.emplace(p, n);
        return p;
      }
    }
    void* p = nullptr;
    if (posix_memalign(&p, 64, n) != 0) throw std::bad_alloc();
    std::lock_guard<std::mutex> lock(s.mutex);
    s.live.emplace(p, n);
    return p;
  }
  static void release(void* p) {
    if (!p) return;
    State& s = state();
    std::lock_guard<std::mutex> lock(s.mutex);
    const auto it = s.live.find(p);
    const std::size_t n = it->second;
    s.live.erase(it);
    s.idle.emplace_back(n, p);
    s.by_size.emplace(n, std::prev(s.idle.end()));
    s.idle_bytes += n;
    while (s.idle_bytes > kMaxIdle) {
      const auto [m, q] = s.idle.front();
      auto range = s.by_size.equal_range(m);
      for (auto i = range.first; i != range.second; ++i)
        if (i->second == s.idle.begin()) {
          s.by_size.erase(i);
          break;
        }
      s.idle.pop_front();
      s.idle_bytes -= m;
      std::free(q);
    }
  }
};

}  // namespace

void install_block_cache() {
  BlockCache::install();
}

}  // namespace ink::torch_impl
