// SPDX-License-Identifier: GPL-3.0-or-later
#include "tile_tree.hpp"

#include <algorithm>
#include <cmath>

namespace shadow::adaptive {
namespace {

int cell(double coordinate, int cells) {
  return std::clamp(static_cast<int>(std::floor(coordinate * cells)), 0, cells - 1);
}

}  // namespace

int level_for_texels(double texels) {
  if (!(texels > kTileSize)) return 0;
  return std::min(static_cast<int>(std::ceil(std::log2(texels / kTileSize))), kMaxLevel);
}

TileKey TileKey::at(int face, int level, double u, double v) {
  const int cells = 1 << level;
  return {face, level, cell(u, cells), cell(v, cells)};
}

float Tile::depth_at(double u, double v) const {
  const double cells = static_cast<double>(1 << key.level);
  const int i = cell(u * cells - key.x, kTileSize);
  const int j = cell(v * cells - key.y, kTileSize);
  return depth[static_cast<size_t>(j) * kTileSize + i];
}

bool Tile::uniform_around(double u, double v, double window_depth) const {
  const double cells = static_cast<double>(1 << key.level);
  const int i = cell(u * cells - key.x, kTileSize);
  const int j = cell(v * cells - key.y, kTileSize);
  const bool lit = window_depth <= depth[static_cast<size_t>(j) * kTileSize + i];
  for (int b = std::max(j - 1, 0); b <= std::min(j + 1, kTileSize - 1); ++b) {
    for (int a = std::max(i - 1, 0); a <= std::min(i + 1, kTileSize - 1); ++a) {
      if ((window_depth <= depth[static_cast<size_t>(b) * kTileSize + a]) != lit) return false;
    }
  }
  return true;
}

void TileTree::reset(int faces, size_t capacity) {
  faces_ = faces;
  // The roots stay whatever the cap: without them no pixel has a map at all.
  capacity_ = std::max(capacity, static_cast<size_t>(faces));
  tiles_.clear();
}

const Tile* TileTree::finest(int face, double u, double v) const {
  auto root = tiles_.find(TileKey{face, 0, 0, 0}.packed());
  if (root == tiles_.end()) return nullptr;
  const Tile* tile = &root->second;
  for (int level = 1; level <= kMaxLevel && tile->resident_children > 0; ++level) {
    auto child = tiles_.find(TileKey::at(face, level, u, v).packed());
    if (child == tiles_.end()) break;
    tile = &child->second;
  }
  return tile;
}

bool TileTree::evict_one(uint64_t frame) {
  auto victim = tiles_.end();
  for (auto it = tiles_.begin(); it != tiles_.end(); ++it) {
    const Tile& tile = it->second;
    if (tile.key.level == 0 || tile.resident_children > 0 || tile.last_used >= frame) continue;
    if (victim == tiles_.end() || tile.last_used < victim->second.last_used) victim = it;
  }
  if (victim == tiles_.end()) return false;
  const TileKey parent = victim->second.key.parent();
  tiles_.erase(victim);
  --tiles_.at(parent.packed()).resident_children;
  return true;
}

void TileTree::insert(const TileKey& key, std::vector<float> depth, uint64_t frame) {
  if (key.level > 0) ++tiles_.at(key.parent().packed()).resident_children;
  tiles_[key.packed()] =
      Tile{.key = key, .depth = std::move(depth), .last_used = frame, .resident_children = 0};
}

std::vector<int> TileTree::tiles_per_level() const {
  std::vector<int> counts;
  for (const auto& [packed, tile] : tiles_) {
    if (static_cast<size_t>(tile.key.level) >= counts.size()) counts.resize(tile.key.level + 1);
    ++counts[tile.key.level];
  }
  return counts;
}

}  // namespace shadow::adaptive
