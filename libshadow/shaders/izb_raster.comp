#version 450 core
// Irregular rasterization (Johnson et al. 2005, §5, §5.1): one invocation per job, a blocker
// triangle in one light view and a block of its cells (irregular_zbuffer.cpp raster_jobs:
// llvmpipe ends an invocation's loops after 65,535 iterations in all). The triangle is
// clipped to w >= u_clip_w_min, projected into the logical grid and rasterized
// conservatively (every cell it overlaps, not only cell centres) within the job's block and
// the views' sample bounds (the paper's viewport clip); cells without samples are
// skipped by the mask (the paper's stencil), and each sample of the cell's list is tested
// against the triangle's edge equations and depth, keeping Znear with an atomic min: the
// scatter writes the paper had to propose as new hardware.
layout(local_size_x = 64) in;
#include "izb_common.glsl"

// irregular_zbuffer.cpp's RasterJob.
struct RasterJob {
  uint triangle, view, x0, y0, x1, y1;  // the block of cells, inclusive
};
layout(std430, binding = 8) readonly buffer Jobs { RasterJob jobs[]; };
uniform int u_job_count;
uniform int u_first_job;  // of this dispatch

bool less_than(vec3 a, vec3 b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

void main() {
  uint j = gl_GlobalInvocationID.x + uint(u_first_job);
  bool valid = j < uint(u_job_count);
  RasterJob job = valid ? jobs[j] : RasterJob(0u, 0u, 1u, 1u, 0u, 0u);
  uint t = job.triangle;
  int view = int(job.view);
  uint grid_fragments = 0u, masked = 0u, visits = 0u, edge_tests = 0u, inside = 0u, passed = 0u;
  uint box_index = uint(view) * 4u;
  ivec4 box = ivec4(bbox[box_index], bbox[box_index + 1u], bbox[box_index + 2u],
                    bbox[box_index + 3u]);
  if (valid && bbox[box_index] != 0xFFFFFFFFu) {
    vec3 v[3] = vec3[3](triangles[3u * t].xyz, triangles[3u * t + 1u].xyz,
                        triangles[3u * t + 2u].xyz);
    // Footprint: clip, project, bound (izb/grid.cpp footprint()).
    vec4 clip[3];
    for (int k = 0; k < 3; ++k) clip[k] = u_clip_from_world[view] * vec4(v[k], 1.0);
    vec4 poly[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      vec4 a = clip[k], b = clip[(k + 1) % 3];
      float da = a.w - u_clip_w_min, db = b.w - u_clip_w_min;
      if (da >= 0.0) poly[n++] = a;
      if ((da >= 0.0) != (db >= 0.0)) poly[n++] = a + (b - a) * (da / (da - db));
    }
    vec2 fv[4];
    vec2 lo = vec2(kFloatMax), hi = vec2(-kFloatMax);
    for (int k = 0; k < n; ++k) {
      fv[k] = (poly[k].xy / poly[k].w * 0.5 + 0.5) * float(u_logical);
      lo = min(lo, fv[k]);
      hi = max(hi, fv[k]);
    }
    vec2 cell_lo = floor(max(lo - kCoverMargin, vec2(-1.0)));
    vec2 cell_hi = floor(min(hi + kCoverMargin, vec2(float(u_logical) + 1.0)));
    int x0 = max(max(max(0, int(cell_lo.x)), box.x), int(job.x0));
    int x1 = min(min(min(u_logical - 1, int(cell_hi.x)), box.z), int(job.x1));
    int y0 = max(max(max(0, int(cell_lo.y)), box.y), int(job.y0));
    int y1 = min(min(min(u_logical - 1, int(cell_hi.y)), box.w), int(job.y1));
    float area = 0.0;
    for (int k = 0; k < n; ++k) {
      vec2 a = fv[k], b = fv[(k + 1) % n];
      area += a.x * b.y - a.y * b.x;
    }
    if (n >= 3 && x0 <= x1 && y0 <= y1 && area != 0.0) {
      float orient = area > 0.0 ? 1.0 : -1.0;
      vec2 en[4];
      for (int k = 0; k < n; ++k) {
        vec2 a = fv[k], b = fv[(k + 1) % n];
        en[k] = vec2(-orient * (b.y - a.y), orient * (b.x - a.x));
      }
      // The triangle's edge equations and plane (izb/grid.cpp setup()).
      vec3 edge[3], anchor[3];
      for (int k = 0; k < 3; ++k) {
        vec3 p = v[k], q = v[(k + 1) % 3];
        float sign = 1.0;
        if (less_than(q, p)) {
          vec3 swap = p;
          p = q;
          q = swap;
          sign = -1.0;
        }
        if (u_light.w != 0.0) {
          edge[k] = sign * cross(p - u_light.xyz, q - u_light.xyz);
          anchor[k] = u_light.xyz;
        } else {
          edge[k] = sign * cross(q - p, u_light.xyz);
          anchor[k] = p;
        }
      }
      vec3 normal = cross(v[1] - v[0], v[2] - v[0]);
      uint cell_base = uint(view * u_logical * u_logical);
      uint head_base = uint(view * u_physical * u_physical);
      for (int lj = y0; lj <= y1; ++lj) {
        for (int li = x0; li <= x1; ++li) {
          float fx = float(li), fy = float(lj);
          if (hi.x < fx - kCoverMargin || lo.x > fx + 1.0 + kCoverMargin ||
              hi.y < fy - kCoverMargin || lo.y > fy + 1.0 + kCoverMargin) {
            continue;
          }
          bool overlaps = true;
          for (int k = 0; k < n; ++k) {
            vec2 e = en[k];
            float cx = e.x > 0.0 ? fx + 1.0 : fx, cy = e.y > 0.0 ? fy + 1.0 : fy;
            if (e.x * (cx - fv[k].x) + e.y * (cy - fv[k].y) <
                -kCoverMargin * (abs(e.x) + abs(e.y))) {
              overlaps = false;
            }
          }
          if (!overlaps) continue;
          ++grid_fragments;
          uint cell = cell_base + uint(lj * u_logical + li);
          if (((mask[cell >> 5] >> (cell & 31u)) & 1u) == 0u) continue;
          ++masked;
          for (uint s = head[head_base + tiled_index(physical_coords(li, lj))]; s != kEmpty;
               s = next[s]) {
            ++visits;
            Sample record = samples[s];
            if (record.cell != cell) continue;  // another logical cell hashed here
            ++edge_tests;
            vec3 o = vec3(record.ox, record.oy, record.oz);
            float e0 = dot(edge[0], o - anchor[0]);
            float e1 = dot(edge[1], o - anchor[1]);
            float e2 = dot(edge[2], o - anchor[2]);
            if (!((e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0)))
              continue;
            ++inside;
            float zp = sample_depth(o);
            vec3 dir = u_light.w != 0.0 ? u_light.xyz - o : u_light.xyz;
            float denom = dot(normal, dir);
            if (denom == 0.0) continue;
            float along = dot(normal, v[0] - o) / denom;
            float z = u_light.w != 0.0 ? (1.0 - along) * zp : zp - along;
            if (!(z > 0.0 && z < zp)) continue;
            uint bits = floatBitsToUint(z);
            if (atomicMin(znear[s], bits) > bits) ++passed;
          }
        }
      }
    }
  }
  uint c = uint(view) * 8u;
  if (grid_fragments != 0u) atomicAdd(counters[c + 1u], grid_fragments);
  if (masked != 0u) atomicAdd(counters[c + 2u], masked);
  if (visits != 0u) atomicAdd(counters[c + 3u], visits);
  if (edge_tests != 0u) atomicAdd(counters[c + 4u], edge_tests);
  if (inside != 0u) atomicAdd(counters[c + 5u], inside);
  if (passed != 0u) atomicAdd(counters[c + 6u], passed);
}
