// SPDX-License-Identifier: GPL-3.0-or-later
// Incremental sweep-and-prune (Lloyd et al. 2004 §3.2.1; Cohen et al. 1995).
//
// Each axis keeps one sorted array of 64-bit endpoint keys: the float value mapped to an
// order-preserving uint32 in the high half, then a max flag, then the box id. Comparing keys
// is comparing (value, min-before-max, id): a total order in which "min_a <= max_b" as floats
// is exactly "key(min_a) < key(max_b)", so the order of the arrays and the float overlap
// tests never disagree, touching rectangles included.
//
// Why the pair set stays right with one batched insertion sort per axis: a pair's overlap is
// a function of the relative order of its four min/max endpoint pairs on the two axes. If
// none of them changed, the overlap did not change. If one changed, the insertion sort
// transposes those two keys exactly once, and at every such transposition we compare the
// pair's overlap at the last commit (prev) with its overlap now (cur) and make the pair set
// agree with "now"; add and erase are idempotent. So each pair ends up right, however the
// two axes' transpositions interleave, and the hash table is touched only for pairs that
// really change (not at every crossing, which at 100K moving boxes is tens of millions).
#include "geom/sweep_prune.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "geom/error.hpp"

namespace geom {
namespace {

static_assert(sizeof(Rect) == 4 * sizeof(float), "Rect must be four packed floats");

constexpr uint64_t kMaxFlag = uint64_t{1} << 31;
constexpr uint64_t kIdMask = kMaxFlag - 1;
constexpr uint64_t kEmptySlot = ~uint64_t{0};

// Order-preserving map of a finite float to uint32 (-0 and +0 both map to +0's code).
inline uint32_t sortable(float v) {
  v += 0.0f;  // -0 -> +0
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  return (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
}

inline uint64_t make_key(float value, uint64_t is_max, uint32_t id) {
  return (uint64_t{sortable(value)} << 32) | (is_max << 31) | id;
}

#if defined(__SSE2__)
// The rectangle overlap test with one packed compare: (a.min, b.min) <= (b.max, a.max) in all
// four lanes.
// The moving box's rectangles are packed once per key, outside the transposition loop.
using PackedRect = __m128;
inline PackedRect pack(const Rect& r) {
  return _mm_loadu_ps(&r.min_x);
}
inline bool overlaps(PackedRect a, const Rect& other) {
  const __m128 b = _mm_loadu_ps(&other.min_x);
  const __m128 mins = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 1, 0));  // a.min, b.min
  const __m128 maxs = _mm_shuffle_ps(b, a, _MM_SHUFFLE(3, 2, 3, 2));  // b.max, a.max
  return _mm_movemask_ps(_mm_cmple_ps(mins, maxs)) == 0xF;
}
#else
using PackedRect = Rect;
inline PackedRect pack(const Rect& r) {
  return r;
}
// The same test without short-circuit branches.
inline bool overlaps(const PackedRect& a, const Rect& b) {
  return (a.min_x <= b.max_x) & (b.min_x <= a.max_x) & (a.min_y <= b.max_y) & (b.min_y <= a.max_y);
}
#endif

inline uint64_t pair_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t{a} << 32) | b;
}

inline size_t slot_of(uint64_t key, size_t mask) {
  return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & mask;
}

// Only the preconditions use it, which release builds compile out.
[[maybe_unused]] inline bool valid_rect(const Rect& r) {
  return std::isfinite(r.min_x) && std::isfinite(r.min_y) && std::isfinite(r.max_x) &&
         std::isfinite(r.max_y) && r.min_x <= r.max_x && r.min_y <= r.max_y;
}

}  // namespace

uint32_t SweepAndPrune::add(const Rect& rect) {
  SHADOWKIT_ASSERT(valid_rect(rect));
  uint32_t id;
  if (!free_ids_.empty()) {
    id = free_ids_.back();
    free_ids_.pop_back();
  } else {
    id = static_cast<uint32_t>(boxes_.size());
    SHADOWKIT_ASSERT(id < kIdMask);
    boxes_.emplace_back();
    state_.push_back(kFree);
  }
  boxes_[id] = {rect, rect};
  state_[id] = kPending;
  pending_.push_back(id);
  return id;
}

void SweepAndPrune::update(uint32_t id, const Rect& rect) {
  SHADOWKIT_ASSERT(id < state_.size() && (state_[id] == kLive || state_[id] == kPending));
  SHADOWKIT_ASSERT(valid_rect(rect));
  boxes_[id].cur = rect;
  if (state_[id] == kPending) boxes_[id].prev = rect;
}

void SweepAndPrune::remove(uint32_t id) {
  SHADOWKIT_ASSERT(id < state_.size() && (state_[id] == kLive || state_[id] == kPending));
  // A pending box never entered the arrays; either way the id stays taken until commit(),
  // so that it cannot come back from add() while pending_ still names it.
  (state_[id] == kLive ? removing_ : cancelled_).push_back(id);
  state_[id] = kRemoving;
}

bool SweepAndPrune::contains(uint32_t id) const {
  return id < state_.size() && state_[id] == kLive;
}

void SweepAndPrune::commit() {
  stats_ = {};
  if (!removing_.empty() || !cancelled_.empty()) drop_removed();
  sort_axis(keys_x_, 0);
  sort_axis(keys_y_, 1);
  if (!pending_.empty()) insert_pending();
  for (Box& box : boxes_) box.prev = box.cur;
}

void SweepAndPrune::on_change(uint32_t a, uint32_t b) {
  if (overlaps(boxes_[a].cur, boxes_[b].cur)) {
    stats_.pairs_added += pair_insert(a, b);
  } else {
    stats_.pairs_removed += pair_erase(a, b);
  }
}

void SweepAndPrune::sort_axis(std::vector<uint64_t>& keys, int axis) {
  // One pass: refresh key i from cur (keys before i are refreshed and sorted), then insert
  // it. Keys after i still hold last commit's values, but they are never compared.
  // The per-transposition test is branch-free (the outcome of a min/max crossing is
  // unpredictable); only the rare real change of a pair branches.
  uint64_t* k = keys.data();
  const size_t n = keys.size();
  const Box* boxes = boxes_.data();
  size_t swaps = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t old = k[i];
    const uint32_t id = static_cast<uint32_t>(old & kIdMask);
    const uint64_t is_max = (old >> 31) & 1;
    const Box& me = boxes[id];
    // Rect is {min_x, min_y, max_x, max_y}: index axis + 2 * is_max, without a branch.
    float corners[4];
    std::memcpy(corners, &me.cur, sizeof(corners));
    const uint64_t key = make_key(corners[axis + 2 * is_max], is_max, id);
    const PackedRect me_prev = pack(me.prev), me_cur = pack(me.cur);
    size_t j = i;
    while (j > 0 && k[j - 1] > key) {
      const uint64_t p = k[j - 1];
      k[j] = p;
      const uint32_t other = static_cast<uint32_t>(p & kIdMask);
      const Box& o = boxes[other];
      // Only a min passing a max can change an overlap; then it changed iff the overlap at
      // the last commit differs from the overlap now.
      const bool mixed = ((p ^ key) & kMaxFlag) != 0;
      if (mixed & (overlaps(me_prev, o.prev) != overlaps(me_cur, o.cur))) on_change(id, other);
      --j;
    }
    swaps += i - j;
    k[j] = key;
  }
  stats_.swaps += swaps;
}

void SweepAndPrune::drop_removed() {
  if (!removing_.empty()) {
    auto removed = [&](uint64_t key) { return state_[key & kIdMask] == kRemoving; };
    keys_x_.erase(std::remove_if(keys_x_.begin(), keys_x_.end(), removed), keys_x_.end());
    keys_y_.erase(std::remove_if(keys_y_.begin(), keys_y_.end(), removed), keys_y_.end());
    for (size_t i = 0; i < pairs_.size();) {
      const BoxPair p = pairs_[i];
      if (state_[p.a] == kRemoving || state_[p.b] == kRemoving) {
        pair_erase(p.a, p.b);  // moves the last pair into i
        ++stats_.pairs_removed;
      } else {
        ++i;
      }
    }
    live_count_ -= removing_.size();
  }
  for (const std::vector<uint32_t>* ids : {&removing_, &cancelled_}) {
    for (uint32_t id : *ids) {
      state_[id] = kFree;
      free_ids_.push_back(id);
    }
  }
  removing_.clear();
  cancelled_.clear();
}

void SweepAndPrune::insert_pending() {
  std::vector<uint32_t> fresh;
  fresh.reserve(pending_.size());
  for (uint32_t id : pending_) {
    if (state_[id] == kPending) fresh.push_back(id);
  }
  pending_.clear();
  if (fresh.empty()) return;
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<uint64_t>& keys = axis == 0 ? keys_x_ : keys_y_;
    std::vector<uint64_t> added;
    added.reserve(fresh.size() * 2);
    for (uint32_t id : fresh) {
      const Rect& r = boxes_[id].cur;
      added.push_back(make_key(axis == 0 ? r.min_x : r.min_y, 0, id));
      added.push_back(make_key(axis == 0 ? r.max_x : r.max_y, 1, id));
    }
    std::sort(added.begin(), added.end());
    std::vector<uint64_t> merged(keys.size() + added.size());
    std::merge(keys.begin(), keys.end(), added.begin(), added.end(), merged.begin());
    keys.swap(merged);
  }
  // One sweep along x: an opening new box is tested against every open box, an opening old
  // box only against the open new ones; each new pair is met exactly once.
  std::vector<uint32_t> open_all, open_new;
  std::vector<uint32_t> where_all(boxes_.size()), where_new(boxes_.size());
  for (const uint64_t key : keys_x_) {
    const uint32_t id = static_cast<uint32_t>(key & kIdMask);
    const bool is_new = state_[id] == kPending;
    if (key & kMaxFlag) {
      const uint32_t at = where_all[id];
      where_all[open_all.back()] = at;
      open_all[at] = open_all.back();
      open_all.pop_back();
      if (is_new) {
        const uint32_t at_new = where_new[id];
        where_new[open_new.back()] = at_new;
        open_new[at_new] = open_new.back();
        open_new.pop_back();
      }
      continue;
    }
    const Rect& r = boxes_[id].cur;
    for (const uint32_t other : is_new ? open_all : open_new) {
      const Rect& o = boxes_[other].cur;
      if (r.min_y <= o.max_y && o.min_y <= r.max_y) stats_.pairs_added += pair_insert(id, other);
    }
    where_all[id] = static_cast<uint32_t>(open_all.size());
    open_all.push_back(id);
    if (is_new) {
      where_new[id] = static_cast<uint32_t>(open_new.size());
      open_new.push_back(id);
    }
  }
  for (uint32_t id : fresh) state_[id] = kLive;
  live_count_ += fresh.size();
}

void SweepAndPrune::pair_grow() {
  std::vector<Slot> old = std::move(table_);
  table_.assign(std::max<size_t>(64, old.size() * 2), Slot{});
  const size_t mask = table_.size() - 1;
  for (const Slot& s : old) {
    if (s.key == kEmptySlot) continue;
    size_t i = slot_of(s.key, mask);
    while (table_[i].key != kEmptySlot) i = (i + 1) & mask;
    table_[i] = s;
  }
}

bool SweepAndPrune::pair_insert(uint32_t a, uint32_t b) {
  if ((pairs_.size() + 1) * 2 > table_.size()) pair_grow();
  const uint64_t key = pair_key(a, b);
  const size_t mask = table_.size() - 1;
  size_t i = slot_of(key, mask);
  while (table_[i].key != kEmptySlot) {
    if (table_[i].key == key) return false;
    i = (i + 1) & mask;
  }
  table_[i] = {key, static_cast<uint32_t>(pairs_.size())};
  pairs_.push_back({std::min(a, b), std::max(a, b)});
  return true;
}

bool SweepAndPrune::pair_erase(uint32_t a, uint32_t b) {
  if (table_.empty()) return false;
  const uint64_t key = pair_key(a, b);
  const size_t mask = table_.size() - 1;
  size_t i = slot_of(key, mask);
  while (table_[i].key != key) {
    if (table_[i].key == kEmptySlot) return false;
    i = (i + 1) & mask;
  }
  const uint32_t index = table_[i].index;
  // Backward-shift deletion keeps every probe sequence unbroken without tombstones.
  for (size_t j = (i + 1) & mask; table_[j].key != kEmptySlot; j = (j + 1) & mask) {
    const size_t home = slot_of(table_[j].key, mask);
    if (((j - home) & mask) >= ((j - i) & mask)) {
      table_[i] = table_[j];
      i = j;
    }
  }
  table_[i] = Slot{};
  // Keep pairs_ dense: move the last pair into the hole and repoint its slot.
  const uint32_t last = static_cast<uint32_t>(pairs_.size() - 1);
  if (index != last) {
    const BoxPair moved = pairs_[last];
    pairs_[index] = moved;
    const uint64_t moved_key = pair_key(moved.a, moved.b);
    size_t s = slot_of(moved_key, mask);
    while (table_[s].key != moved_key) s = (s + 1) & mask;
    table_[s].index = index;
  }
  pairs_.pop_back();
  return true;
}

bool SweepAndPrune::overlapping(uint32_t a, uint32_t b) const {
  if (table_.empty()) return false;
  const uint64_t key = pair_key(a, b);
  const size_t mask = table_.size() - 1;
  for (size_t i = slot_of(key, mask); table_[i].key != kEmptySlot; i = (i + 1) & mask) {
    if (table_[i].key == key) return true;
  }
  return false;
}

}  // namespace geom
