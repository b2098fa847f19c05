// SPDX-License-Identifier: GPL-3.0-or-later
// Incremental sweep-and-prune over the two axes of a light's image plane: the overlap tests
// of CC shadow volumes (Lloyd et al. 2004 §3.2.1, "Temporal Coherence", after Cohen, Lin,
// Manocha and Ponamgi 1995), kept up to date frame after frame.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace geom {

// A closed rectangle in the light's image plane (min <= max on both axes).
struct Rect {
  float min_x = 0.0f;
  float min_y = 0.0f;
  float max_x = 0.0f;
  float max_y = 0.0f;
};

// Whether two closed rectangles share a point.
inline bool overlaps(const Rect& a, const Rect& b) {
  return a.min_x <= b.max_x && b.min_x <= a.max_x && a.min_y <= b.max_y && b.min_y <= a.max_y;
}

// Two boxes whose rectangles overlap (closed intervals on both axes); a < b.
struct BoxPair {
  uint32_t a = 0;
  uint32_t b = 0;
  bool operator==(const BoxPair&) const = default;
};

// What the last commit() did, for benchmarks and tests.
struct SweepStats {
  size_t swaps = 0;  // endpoint transpositions of the insertion sorts
  size_t pairs_added = 0;
  size_t pairs_removed = 0;
};

// The set of overlapping pairs among a changing set of rectangles. add/update/remove are
// O(1) and take effect at the next commit(), which
//  - drops removed boxes (one linear compaction, only when there are removals),
//  - re-sorts each axis's endpoint array by one insertion-sort pass (temporal coherence: the
//    cost is the number of endpoints plus the number of transpositions), changing the pair
//    set only where a transposition of a min and a max changes a pair's overlap,
//  - inserts added boxes in one batch: their endpoints are sorted and merged (never one
//    insertion sort per box, which is quadratic), their pairs found by one sweep.
// The expected cost per commit is O(n + k + s): n boxes, k pair changes, s transpositions.
// Ids are small integers, reused after the commit that removes them. Coordinates must be
// finite (NaN is a precondition violation); -0 is treated as +0.
class SweepAndPrune {
 public:
  uint32_t add(const Rect& rect);
  void update(uint32_t id, const Rect& rect);
  void remove(uint32_t id);
  void commit();

  // Current pairs (as of the last commit), in no particular order.
  std::span<const BoxPair> pairs() const { return pairs_; }
  bool overlapping(uint32_t a, uint32_t b) const;
  // Live boxes after the last commit (added ones count once committed).
  size_t box_count() const { return live_count_; }
  bool contains(uint32_t id) const;
  const Rect& rect(uint32_t id) const { return boxes_[id].cur; }
  const SweepStats& last_stats() const { return stats_; }

 private:
  enum : uint8_t { kFree = 0, kPending = 1, kLive = 2, kRemoving = 3 };
  struct Box {
    Rect cur;   // as of the latest update
    Rect prev;  // at the last commit (next to cur: one cache line per box in the sort)
  };
  struct Slot {
    uint64_t key = ~uint64_t{0};
    uint32_t index = 0;
  };

  void sort_axis(std::vector<uint64_t>& keys, int axis);
  void on_change(uint32_t a, uint32_t b);
  void insert_pending();
  void drop_removed();
  bool pair_insert(uint32_t a, uint32_t b);
  bool pair_erase(uint32_t a, uint32_t b);
  void pair_grow();

  std::vector<Box> boxes_;  // per id
  std::vector<uint8_t> state_;
  std::vector<uint32_t> free_ids_;
  std::vector<uint32_t> pending_;
  std::vector<uint32_t> removing_;   // live boxes to drop at commit
  std::vector<uint32_t> cancelled_;  // pending boxes removed before their first commit
  std::vector<uint64_t> keys_x_;     // sorted endpoint keys: value, max flag, id
  std::vector<uint64_t> keys_y_;
  std::vector<BoxPair> pairs_;
  std::vector<Slot> table_;  // open addressing, linear probing, power-of-two size
  size_t live_count_ = 0;
  SweepStats stats_;
};

}  // namespace geom
