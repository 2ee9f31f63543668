#pragma once
// Binary-heap open list with lazy deletion, shared by the grid searches.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <queue>
#include <utility>
#include <vector>

namespace ink {

/// Min-heap of (priority, node); stale entries are skipped by the caller (closed check).
class GridQueue {
 public:
  void push(double f, int node) { heap_.emplace(f, node); }
  bool empty() const { return heap_.empty(); }
  /// Removes and returns the node of smallest priority.
  int pop() {
    const int n = heap_.top().second;
    heap_.pop();
    return n;
  }
  void clear() { heap_ = decltype(heap_)(); }

 private:
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

/// Monotone bucket queue for A* with a consistent heuristic: priorities are quantized to
/// `width` and popped bucket by bucket (last in, first out inside a bucket, which breaks ties
/// towards deeper nodes). The found path is optimal to within `width` per popped bucket
/// boundary, i.e. within `width` overall for a monotone f.
class BucketQueue {
 public:
  BucketQueue() = default;
  BucketQueue(double base, double width) { reset(base, width); }
  /// Empties the queue for a new search, keeping its memory.
  void reset(double base, double width) {
    base_ = base;
    inv_ = 1.0 / width;
    cursor_ = 0;
    size_ = 0;
    std::fill(head_.begin(), head_.end(), -1);
    entries_.clear();
  }
  /// `f` must be finite (the caller skips nodes with an infinite estimate).
  void push(double f, int node) {
    assert(std::isfinite(f));
    long k = static_cast<long>((f - base_) * inv_);
    if (k < cursor_) k = cursor_;
    if (static_cast<std::size_t>(k) >= head_.size())
      head_.resize(static_cast<std::size_t>(k) * 2 + 64, -1);
    entries_.push_back({node, head_[k]});
    head_[k] = static_cast<int>(entries_.size()) - 1;
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  int pop() {
    while (head_[cursor_] < 0) ++cursor_;
    const Entry e = entries_[head_[cursor_]];
    head_[cursor_] = e.next;
    --size_;
    return e.node;
  }

 private:
  struct Entry {
    int node, next;  ///< next: previous entry of the same bucket (a singly linked stack)
  };
  double base_ = 0, inv_ = 1;
  long cursor_ = 0;
  std::size_t size_ = 0;
  std::vector<int> head_;       ///< per bucket: index of its newest entry, -1 when empty
  std::vector<Entry> entries_;  ///< all pushes, never freed during one search
};

/// The 8 neighbour offsets (dc, dr) and their planar lengths in pixels.
constexpr int kNbrDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kNbrDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr double kNbrLen[8] = {
    1, 1, 1, 1, 1.4142135623730951, 1.4142135623730951, 1.4142135623730951, 1.4142135623730951};

}  // namespace ink
