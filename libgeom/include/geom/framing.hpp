// SPDX-License-Identifier: GPL-3.0-or-later
// A default camera and light for scenes that bring none (OBJ/PLY/OFF/STL, bare glTF).
#pragma once

#include "geom/mesh.hpp"
#include "geom/scene.hpp"

namespace geom {

// A perspective camera (yfov 0.8 rad) looking at the centre of `bounds` from above and to
// the front-right (direction (1, 0.8, 1.4) in world space, +Y up), far enough that the
// bounding sphere fits the vertical and horizontal field for `aspect` (width / height).
// znear is 1% of the bounding radius, zfar infinite. Empty bounds give a unit-cube frame.
Camera frame_camera(const Bounds& bounds, double aspect = 4.0 / 3.0);

// A point light above and to the front-left of the bounds (centre + radius * (-1, 2.5, 0.8)),
// so that shadows fall on the scene and towards the default camera. Empty bounds: unit cube.
Light frame_light(const Bounds& bounds);

}  // namespace geom
