// SPDX-License-Identifier: GPL-3.0-or-later
// Tiny meshes as OBJ text, for tests that write input files for the CLI.
#pragma once

namespace testing_support {

// A closed unit cube, outward (8 vertices, 12 triangles).
inline constexpr const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
    "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\n"
    "f 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";

// The same cube with one triangle missing (z = 1 side): a one-triangle hole.
inline constexpr const char* kOpenCubeObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
    "f 1 3 2\nf 2 3 4\nf 5 6 7\n"
    "f 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";

}  // namespace testing_support
