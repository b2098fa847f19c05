# libshadow: the renderer (OpenGL 4.5 through EGL, Embree reference). One source file per line.
#
# Layout (methods/ use cc/, izb/, adaptive/ and volumes/; nothing outside methods/ includes a method):
#   include/shadow/  public: renderer, frame, frame times, method registry, stats, image and mask,
#                    ray_traced
#   src/             the frame loop: renderer.cpp (Renderer), frame_context.* (FrameTargets,
#                    FrameContext, the shading resolve), gpu_scene, light_view, depth_map,
#                    visibility_texture, eye_depth, and the sources of the public headers (frame, frame_times, image, stats,
#                    ray_traced: everything Embree)
#   src/gl/          context (EGL headless, GLFW window), object handles, programs and shader
#                    sources, the pass timer, the program cache
#   src/volumes/     the shared shadow-volume buffers and their counting passes (buffers.*), and
#                    passes.hpp: one pass-state row per stencil-volume pass of every method
#   src/cc/          CC shadow volumes (Lloyd et al. 2004), by the paper's sections: casters (k-d
#                    sub-objects and silhouettes), culling (3.1), clamping (3.2.1), slicing
#                    (3.2.2-3.2.3), volumes (3.3), pipeline (one frame, in 4's order), costs (V > R)
#   src/izb/         the irregular z-buffer's grid of lists (Johnson et al. 2005) and its CPU back end
#   src/adaptive/    the adaptive shadow map's quadtree of depth tiles with its LRU cap, and the
#                    eye pixels' light-image samples and footprints (Fernando et al. 2001)
#   src/deep/        the deep shadow map's visibility functions, their compression, and the map's
#                    build from light rays (Lokovic and Veach 2000)
#   src/methods/     one file per method, and the registry: shadow_map, stencil_volume, hybrid,
#                    cc_volume, irregular_zbuffer, adaptive_shadow_map, deep_shadow_map,
#                    reference (rt)
#   shaders/         GLSL, embedded into the library at build time
find_library(EGL_LIBRARY EGL REQUIRED)

# GLSL sources, embedded as string literals into a generated .cpp in the build dir.
set(SHADOW_SHADERS
  shaders/common.glsl
  shaders/shading_normal.glsl
  shaders/scene.vert
  shaders/surface.glsl
  shaders/gbuffer.frag
  shaders/fullscreen.vert
  shaders/shade.glsl
  shaders/resolve.frag
  shaders/forward.frag
  shaders/shadow_map.vert
  shaders/shadow_map.frag
  shaders/shadow_map_conservative.geom
  shaders/stencil_volume.frag
  shaders/lit_first_shadowed.frag
  shaders/volume_overlay.frag
  shaders/shadow_lookup.glsl
  shaders/hybrid_common.glsl
  shaders/hybrid_volume.glsl
  shaders/hybrid_classify.comp
  shaders/hybrid_bin.comp
  shaders/hybrid_scan.comp
  shaders/hybrid_rows.comp
  shaders/hybrid_raster.comp
  shaders/hybrid_combine.comp
  shaders/hybrid_mask.frag
  shaders/izb_common.glsl
  shaders/izb_insert.comp
  shaders/izb_raster.comp
  shaders/izb_visibility.comp
  shaders/cc_boxes.vert
  shaders/cc_boxes.frag
  shaders/cc_slices.comp
  shaders/deep_lookup.glsl
)
include(cmake/embed_shaders.cmake)
shadow_embed_shaders(${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp ${SHADOW_SHADERS})

add_library(shadow STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
  src/gl/context.cpp
  src/gl/gl.cpp
  src/gl/program.cpp
  src/gl/pass_timer.cpp
  src/gl/program_cache.cpp
  src/frame.cpp
  src/frame_times.cpp
  src/stats.cpp
  src/gpu_scene.cpp
  src/renderer.cpp
  src/frame_context.cpp
  src/light_view.cpp
  src/depth_map.cpp
  src/visibility_texture.cpp
  src/image.cpp
  src/ray_traced.cpp
  src/volumes/buffers.cpp
  src/volumes/passes.cpp
  src/cc/pipeline.cpp
  src/cc/slicing.cpp
  src/cc/culling.cpp
  src/cc/clamping.cpp
  src/cc/costs.cpp
  src/cc/casters.cpp
  src/cc/volumes.cpp
  src/izb/grid.cpp
  src/adaptive/tile_tree.cpp
  src/adaptive/light_samples.cpp
  src/deep/visibility_function.cpp
  src/deep/deep_map.cpp
  src/methods/registry.cpp
  src/methods/shadow_map.cpp
  src/methods/stencil_volume.cpp
  src/methods/hybrid.cpp
  src/methods/cc_volume.cpp
  src/methods/irregular_zbuffer.cpp
  src/methods/reference.cpp
  src/methods/adaptive_shadow_map.cpp
  src/methods/deep_shadow_map.cpp
)
target_include_directories(shadow PUBLIC include PRIVATE src)
target_link_libraries(shadow
  PUBLIC geom glm::glm
  PRIVATE shadowkit_warnings PkgConfig::EPOXY ${EGL_LIBRARY} glfw embree TBB::tbb nlohmann_json::nlohmann_json)
