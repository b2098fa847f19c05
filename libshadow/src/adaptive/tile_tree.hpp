// SPDX-License-Identifier: GPL-3.0-or-later
// The adaptive shadow map's storage (Fernando, Fernandez, Bala and Greenberg, "Adaptive
// shadow maps", SIGGRAPH 2001): per light view (1, or 6 cube faces) a quadtree of fixed-size
// depth tiles over the view's [0,1]^2 image. Level L splits the image into 2^L x 2^L tiles,
// so a tile at level L has texels 2^L times finer than the one root tile. The tree holds at
// most `capacity` tiles (the memory cap); when full, the least recently used leaf gives way
// (the paper's LRU tile cache), never a root and never a tile the current frame has used.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace shadow::adaptive {

inline constexpr int kTileSize = 32;  // depth texels per tile side
inline constexpr int kMaxLevel = 10;  // 32 * 2^10 = 32768 texels per side at the finest
inline constexpr size_t kTileBytes = size_t{kTileSize} * kTileSize * sizeof(float);

// The coarsest level with at least `texels` texels per side (0 for none).
int level_for_texels(double texels);

struct TileKey {
  int face = 0;   // light view
  int level = 0;  // 0 = the root
  int x = 0;      // column, 0 .. 2^level - 1, along the image's u
  int y = 0;      // row along v (v = 0 at the bottom, the GL texture convention)

  uint64_t packed() const {
    return (uint64_t(face) << 56) | (uint64_t(level) << 48) | (uint64_t(x) << 24) | uint64_t(y);
  }
  // The tile of `level` over image point (u, v) of `face`.
  static TileKey at(int face, int level, double u, double v);
  TileKey parent() const { return {face, level - 1, x / 2, y / 2}; }
};

struct Tile {
  TileKey key;
  std::vector<float> depth;  // kTileSize^2 window depths, row 0 at v's low end
  uint64_t last_used = 0;    // frame number
  int resident_children = 0;

  // The depth texel under image point (u, v), which the tile must cover (clamped to it).
  float depth_at(double u, double v) const;
  // Whether a window depth compares lit against the texel under (u, v) and against each of
  // its 8 neighbours (clamped to the tile) alike: false where a shadow boundary runs by.
  bool uniform_around(double u, double v, double window_depth) const;
};

class TileTree {
 public:
  void reset(int faces, size_t capacity);
  int faces() const { return faces_; }
  size_t capacity() const { return capacity_; }
  size_t size() const { return tiles_.size(); }
  bool full() const { return tiles_.size() >= capacity_; }

  // The finest resident tile over (u, v) of `face` (descending from the root while a child
  // is resident); nullptr only when the face's root is missing.
  const Tile* finest(int face, double u, double v) const;
  Tile* finest(int face, double u, double v) {
    return const_cast<Tile*>(static_cast<const TileTree*>(this)->finest(face, u, v));
  }
  bool contains(const TileKey& key) const { return tiles_.count(key.packed()) != 0; }

  // Frees one slot: drops the least recently used leaf not used since `frame`. False when
  // every tile is a root or was used in this frame.
  bool evict_one(uint64_t frame);
  // Adds a tile (its parent must be resident unless it is a root).
  void insert(const TileKey& key, std::vector<float> depth, uint64_t frame);

  std::vector<int> tiles_per_level() const;  // index = level, up to the deepest resident
  template <class F>
  void for_each(F&& f) const {
    for (const auto& [packed, tile] : tiles_) f(tile);
  }

 private:
  int faces_ = 0;
  size_t capacity_ = 0;
  std::unordered_map<uint64_t, Tile> tiles_;
};

}  // namespace shadow::adaptive
