// SPDX-License-Identifier: GPL-3.0-or-later
// The Embree reference for the methods: its API is public (shadow/ray_traced.hpp, no Embree
// types), so tests and benchmarks can trace without GL; this header is the methods' name for it.
#pragma once

#include "shadow/ray_traced.hpp"
