# Tests mirror the sources: tests/geom for libgeom, tests/shadow for libshadow, tests/cli for
# the command line. Label "parse" (the only one) marks the input-parsing tests that the
# sanitizer build runs: readers, validation and repair on the corpus, the CLI on bad input.
shadowkit_add_test(scene_writer_test SOURCES geom/scene_writer_test.cpp LIBS geom test_support
  LABELS parse)
# Materials, textures, normals and uvs: read from corpus models, kept by save_scene and prep.
shadowkit_add_test(materials_test SOURCES geom/materials_test.cpp LIBS geom test_support
  LABELS parse)

# Readers and writers: exact tiny cases, the corpus sweep, and the benchmark against CGAL's
# polygon-soup reader.
shadowkit_add_test(io_test SOURCES geom/io_test.cpp LIBS geom LABELS parse)
# Hostile files: URIs outside the scene, FIFOs, lying sizes, deep JSON, impossible counts.
shadowkit_add_test(hostile_input_test SOURCES geom/hostile_input_test.cpp LIBS geom test_support
  LABELS parse)
shadowkit_add_test(io_corpus_test SOURCES geom/io_corpus_test.cpp LIBS geom test_support
  LABELS parse)
if(SHADOWKIT_BUILD_BENCHMARKS)
  add_executable(bench_io bench/io_bench.cpp)
  target_link_libraries(bench_io PRIVATE geom CGAL::CGAL benchmark::benchmark shadowkit_warnings)
  target_compile_definitions(bench_io PRIVATE SHADOWKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_library(test_support STATIC support/cli_runner.cpp)
target_include_directories(test_support PUBLIC .)
target_compile_definitions(test_support PRIVATE
  SHADOWKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHADOWKIT_CLI="$<TARGET_FILE:shadowkit>")
target_link_libraries(test_support PRIVATE shadowkit_warnings)
add_dependencies(test_support shadowkit)

shadowkit_add_test(check_cli_test SOURCES cli/check_cli_test.cpp
  LIBS test_support nlohmann_json::nlohmann_json LABELS parse)

shadowkit_add_test(repair_test SOURCES geom/repair_test.cpp LIBS geom test_meshes test_support)
shadowkit_add_test(isolated_test SOURCES geom/isolated_test.cpp LIBS geom test_support)
target_include_directories(isolated_test PRIVATE ${PROJECT_SOURCE_DIR}/libgeom/src)
shadowkit_add_test(repair_corpus_test SOURCES geom/repair_corpus_test.cpp
  LIBS geom test_support LABELS parse)
shadowkit_add_test(repair_budget_test SOURCES geom/repair_budget_test.cpp
  LIBS geom test_support)
# repair on every corpus file (CGAL has crashed and hung on public models), one test each.
# Not under the sanitizers: a few minutes of CGAL here already.
shadowkit_add_test(repair_sweep_test SOURCES cli/repair_sweep_test.cpp LIBS geom test_support)
shadowkit_add_test(repair_cli_test SOURCES cli/repair_cli_test.cpp
  LIBS test_support test_meshes nlohmann_json::nlohmann_json LABELS parse)

# Validation: hand-built meshes (test_meshes, reusable by other tests), the corpus sweep,
# and the benchmark against CGAL's own self-intersection test.
add_library(test_meshes STATIC geom/test_meshes.cpp)
target_include_directories(test_meshes PUBLIC geom)
target_link_libraries(test_meshes PUBLIC geom PRIVATE shadowkit_warnings)
shadowkit_add_test(validate_test SOURCES geom/validate_test.cpp LIBS geom test_meshes)
target_include_directories(validate_test PRIVATE ${PROJECT_SOURCE_DIR}/libgeom/src)
shadowkit_add_test(validate_corpus_test SOURCES geom/validate_corpus_test.cpp LIBS geom test_support
  LABELS parse)
if(SHADOWKIT_BUILD_BENCHMARKS)
  add_executable(bench_validate bench/validate_bench.cpp)
  target_link_libraries(bench_validate PRIVATE geom test_meshes CGAL::CGAL TBB::tbb
    benchmark::benchmark shadowkit_warnings)
  target_compile_definitions(bench_validate PRIVATE SHADOWKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(bench_validate PRIVATE ${PROJECT_SOURCE_DIR}/libgeom/src)
endif()
shadowkit_add_test(sweep_prune_test SOURCES geom/sweep_prune_test.cpp LIBS geom)
shadowkit_add_test(light_space_test SOURCES geom/light_space_test.cpp LIBS geom)
shadowkit_add_test(occupied_intervals_test SOURCES geom/occupied_intervals_test.cpp LIBS geom)
shadowkit_add_test(loop_caps_test SOURCES geom/loop_caps_test.cpp LIBS geom)
shadowkit_add_test(winding_number_test SOURCES geom/winding_number_test.cpp LIBS geom test_meshes)
# The receiving floor of --ground.
shadowkit_add_test(ground_test SOURCES geom/ground_test.cpp LIBS geom test_meshes)
shadowkit_add_test(prepared_test SOURCES geom/prepared_test.cpp
  LIBS geom test_support nlohmann_json::nlohmann_json LABELS parse)
target_include_directories(prepared_test PRIVATE ${PROJECT_SOURCE_DIR}/libgeom/src)

# Sample scenes (issue 4).
shadowkit_add_test(scenes_test SOURCES geom/scenes_test.cpp LIBS samples geom)
if(SHADOWKIT_BUILD_BENCHMARKS)
  # Bullet is a benchmark peer only: linked into bench_sap and nothing else.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(BULLET IMPORTED_TARGET bullet)
  if(BULLET_FOUND)
    add_executable(bench_sap bench/sap_bench.cpp)
    target_link_libraries(bench_sap PRIVATE geom PkgConfig::BULLET benchmark::benchmark
      shadowkit_warnings)
  endif()
endif()

# Edge adjacency, silhouettes, shadow volumes, k-d sub-objects, scene hierarchy (issue 3).
shadowkit_add_test(adjacency_test SOURCES geom/adjacency_test.cpp LIBS geom)
shadowkit_add_test(silhouette_test SOURCES geom/silhouette_test.cpp LIBS geom)
shadowkit_add_test(convexity_test SOURCES geom/convexity_test.cpp LIBS geom)
shadowkit_add_test(shadow_volume_test SOURCES geom/shadow_volume_test.cpp LIBS geom)
shadowkit_add_test(soup_volume_test SOURCES geom/soup_volume_test.cpp LIBS geom)
shadowkit_add_test(closed_parts_test SOURCES geom/closed_parts_test.cpp LIBS geom)
# Shadow proxies: OpenMesh's decimation kept inside the blocker, through the prepared file.
shadowkit_add_test(shadow_proxy_test SOURCES geom/shadow_proxy_test.cpp
  LIBS geom test_meshes test_support)
shadowkit_add_test(kd_split_test SOURCES geom/kd_split_test.cpp LIBS geom)
shadowkit_add_test(hierarchy_test SOURCES geom/hierarchy_test.cpp LIBS geom)
shadowkit_add_test(prep_corpus_test SOURCES geom/prep_corpus_test.cpp LIBS geom test_support
  LABELS parse)
if(SHADOWKIT_BUILD_BENCHMARKS AND SHADOWKIT_BUILD_RENDERER)
  # Embree is linked here only, as the baseline of the k-d split benchmark.
  add_executable(bench_prep bench/prep_bench.cpp)
  target_link_libraries(bench_prep PRIVATE geom embree benchmark::benchmark shadowkit_warnings)
endif()
# The renderer under ASan + UBSan (label sanitize-render in the sanitizer build, which CI
# runs): per method a small scene's stats and masks, the ray tracer, the context, bench and
# render of a prepared file. The whole suite there takes too long for every CI run.
if(SHADOWKIT_BUILD_RENDERER)
  shadowkit_add_test(image_test SOURCES shadow/image_test.cpp LIBS shadow LABELS parse)
  shadowkit_add_test(ray_traced_test SOURCES shadow/ray_traced_test.cpp LIBS shadow samples geom
    SANITIZE_SUBSET "RayTracedMask.PointLight:RayTracedMask.SpotLightCone:RayTracedMask.DirectionalLight")
  shadowkit_add_test(scene_compare_cli_test SOURCES cli/scene_compare_cli_test.cpp
    LIBS shadow geom test_support nlohmann_json::nlohmann_json LABELS parse)
  shadowkit_add_test(bench_cli_test SOURCES cli/bench_cli_test.cpp
    LIBS shadow geom test_support nlohmann_json::nlohmann_json
    SANITIZE_SUBSET "BenchCli.JsonHeaderDescribesTheFrame")
  # --ground, --camera-pos, --look-at, --light-* of render and bench.
  shadowkit_add_test(view_cli_test SOURCES cli/view_cli_test.cpp
    LIBS shadow geom test_support nlohmann_json::nlohmann_json LABELS parse)
  # render reads prep's output: same masks, prep's verdicts.
  shadowkit_add_test(render_prepared_cli_test SOURCES cli/render_prepared_cli_test.cpp
    LIBS shadow geom test_support test_meshes nlohmann_json::nlohmann_json
    SANITIZE_SUBSET "RenderPreparedCli.APreparedCorpusModelRendersTheMaskOfItsSource")
  # render -m asm: --asm-memory, the stats keys, --viz tiles.
  shadowkit_add_test(asm_cli_test SOURCES cli/asm_cli_test.cpp
    LIBS shadow geom test_support nlohmann_json::nlohmann_json)
  # scene foliage, render -m dsm|rt --visibility, compare --visibility, the --dsm-* flags.
  shadowkit_add_test(dsm_cli_test SOURCES cli/dsm_cli_test.cpp
    LIBS shadow geom test_support nlohmann_json::nlohmann_json)
  # Renderer core (issue 4): headless context, shadow maps, stencil volumes vs rt.
  # Not the timed frames of every method (25 s here, 221 s under the sanitizers): bench's
  # case runs the frame loop.
  shadowkit_add_test(context_test SOURCES shadow/context_test.cpp LIBS shadow samples geom test_meshes
    SANITIZE_SUBSET "Context.*:Registry.*:Renderer.*:-Renderer.TimedFramesLeaveEveryMethodsMaskAndStatsAlone")
  # DrawOrder's and SilhouetteBackFaces' unit tests read GpuScene's header from libshadow/src.
  target_include_directories(context_test PRIVATE ${PROJECT_SOURCE_DIR}/libshadow/src)
  # make_frame's camera and light overrides (--camera-pos, --light-dir, ...).
  shadowkit_add_test(frame_test SOURCES shadow/frame_test.cpp LIBS shadow samples geom)
  shadowkit_add_test(stencil_volume_test SOURCES shadow/stencil_volume_test.cpp LIBS shadow samples geom
    SANITIZE_SUBSET "StencilVolume.StatsJsonHasTheContractKeys:StencilVolume.ZFailCorrectWithEyeInsideShadowZPassIsNot:StencilVolume.SoupCountsPastTheStencilsRange")
  # Shading from materials: base colour textures and vertex normals; masks unchanged.
  shadowkit_add_test(material_shading_test SOURCES shadow/material_shading_test.cpp
    LIBS shadow samples geom test_support
    SANITIZE_SUBSET "MaterialShading.MissingTextureFallsBackToFactor:MaterialShading.VertexNormalsShadeButDoNotMask")
  shadowkit_add_test(hybrid_test SOURCES shadow/hybrid_test.cpp LIBS shadow samples geom
    SANITIZE_SUBSET "Hybrid.StatisticsAreConsistent:Hybrid.SilhouetteVizShowsTheFourClasses")
  shadowkit_add_test(corpus_models_test SOURCES shadow/corpus_models_test.cpp
    LIBS shadow samples geom test_support)
  # CC shadow volumes (issue 6): culled and clamped volumes, masks equal to sv-zfail's.
  shadowkit_add_test(cc_volume_test SOURCES shadow/cc_volume_test.cpp LIBS shadow samples geom test_meshes
    SANITIZE_SUBSET "CcVolume.StatsJsonHasTheCcKeys:CcVolume.CullsHiddenAndUnseenCastersExactly")
  target_include_directories(cc_volume_test PRIVATE ${PROJECT_SOURCE_DIR}/libshadow/src)
  shadowkit_add_test(shadow_map_test SOURCES shadow/shadow_map_test.cpp LIBS shadow samples geom
    SANITIZE_SUBSET "ShadowMap.SampleScenesReportedAgainstReference")
  # Adaptive shadow maps: every sample view and light kind vs rt and sm, the LRU cap, the
  # progressive refinement. The tile tree's unit test reads its header from libshadow/src.
  shadowkit_add_test(asm_test SOURCES shadow/asm_test.cpp LIBS shadow samples geom
    SANITIZE_SUBSET "Asm.StatsJsonHasTheAsmKeys:AsmTileTree.*")
  target_include_directories(asm_test PRIVATE ${PROJECT_SOURCE_DIR}/libshadow/src)
  # Deep shadow maps and rt's transmittance: the compression's bound, sheets and cut-outs,
  # the foliage goal against rt, the opaque scenes against sm, every light kind. The
  # functions' unit tests read their header from libshadow/src.
  shadowkit_add_test(dsm_test SOURCES shadow/dsm_test.cpp LIBS shadow samples geom
    SANITIZE_SUBSET "DsmFunction.*:RtTransmittance.*:Dsm.StatsJsonHasTheDsmKeysAndTheMapIsKept")
  target_include_directories(dsm_test PRIVATE ${PROJECT_SOURCE_DIR}/libshadow/src)
  # Irregular z-buffer (issue 7): the grid of lists, both back ends vs rt. Its unit tests
  # read the layout header from libshadow/src.
  shadowkit_add_test(irregular_zbuffer_test SOURCES shadow/irregular_zbuffer_test.cpp
    LIBS shadow samples geom
    SANITIZE_SUBSET "Izb.TableOneStatsAreConsistent:Izb.BackEndsAgreeWhereOneTriangleCoversMostOfTheGrid")
  target_include_directories(irregular_zbuffer_test PRIVATE ${PROJECT_SOURCE_DIR}/libshadow/src)
endif()
if(SHADOWKIT_BUILD_BENCHMARKS AND SHADOWKIT_BUILD_RENDERER)
  add_executable(bench_ray_traced bench/ray_traced_bench.cpp)
  target_link_libraries(bench_ray_traced PRIVATE shadow samples geom benchmark::benchmark shadowkit_warnings)
  # render's start: a raw corpus model against the same model prepared.
  add_executable(bench_startup bench/startup_bench.cpp)
  target_link_libraries(bench_startup PRIVATE shadow geom test_support benchmark::benchmark
    shadowkit_warnings)
endif()
shadowkit_add_test(prep_cli_test SOURCES cli/prep_cli_test.cpp
  LIBS test_support nlohmann_json::nlohmann_json LABELS parse)
if(SHADOWKIT_FUZZ)
  add_subdirectory(fuzz)
endif()
