// SPDX-License-Identifier: GPL-3.0-or-later
// Lists of face ids, one per group (a mesh's pieces, its closed parts), in one flat array:
// ready for a glTF binary buffer, and cheap to hand on.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace geom {

// Group g holds faces[first[g], first[g + 1]); first always starts with 0.
struct FaceGroups {
  std::vector<uint32_t> first{0};
  std::vector<uint32_t> faces;

  size_t size() const { return first.size() - 1; }
  bool empty() const { return size() == 0; }
  std::span<const uint32_t> operator[](size_t group) const {
    return std::span(faces).subspan(first[group], first[group + 1] - first[group]);
  }
  void add(std::span<const uint32_t> group) {
    faces.insert(faces.end(), group.begin(), group.end());
    first.push_back(static_cast<uint32_t>(faces.size()));
  }
  // Whether the arrays describe groups of faces of a mesh with `face_count` faces: offsets
  // that start at 0, never fall and end at the face list's size, and ids below face_count.
  bool well_formed(size_t face_count) const {
    if (first.empty() || first.front() != 0 || first.back() != faces.size()) return false;
    for (size_t g = 0; g + 1 < first.size(); ++g) {
      if (first[g] > first[g + 1]) return false;
    }
    for (uint32_t f : faces) {
      if (f >= face_count) return false;
    }
    return true;
  }
};

}  // namespace geom
