// SPDX-License-Identifier: GPL-3.0-or-later
// One texel's visibility function of a deep shadow map (Lokovic and Veach, SIGGRAPH 2000,
// §3-4; the survey's §4): the light's transmittance against depth, averaged over the texel's
// samples, and its error-bounded piecewise-linear compression.
#pragma once

#include <span>
#include <vector>

namespace shadow::deep {

// A vertex of a piecewise-linear visibility function: depth (world units along the light
// view's axis) and the transmittance there. Two vertices at one depth are a jump.
struct Vertex {
  float depth = 0.0f;
  float transmittance = 1.0f;
};

// One sample's surface at `depth` taking `drop` of the texel's average (the sample's
// transmittance before it less after it, over the sample count).
struct Step {
  float depth = 0.0f;
  float drop = 0.0f;
};

// The average of the samples' step functions (1 before the first step, less each drop from
// its depth on), compressed by Lokovic and Veach's greedy algorithm: each segment is drawn
// as far as a line stays within `error` of the function at every step's depth (a corridor
// of slopes that narrows with each one), then the next segment starts where it ended. The
// function is piecewise constant between the steps, so the result is within `error` of it
// at every depth; steps at one depth act together, and a jump larger than 2 * error stays
// a jump. `steps` is sorted in place. No steps: no vertices (the light passes wholly).
std::vector<Vertex> compress_steps(std::span<Step> steps, float error);

// The function at `depth`: the first vertex's transmittance before it, the last's after
// it, linear between (after a jump, its second vertex); 1 for no vertices. The shading
// pass's deep_lookup.glsl computes the same.
float evaluate(std::span<const Vertex> function, float depth);

}  // namespace shadow::deep
