# libgeom: pure geometry, no OpenGL. CGAL and OpenMesh stay inside src/cgal and src/openmesh.
add_library(geom STATIC
  src/mesh.cpp
  src/scene.cpp
  src/framing.cpp
  src/ground.cpp
  src/weld.cpp
  src/io/io.cpp
  src/io/obj.cpp
  src/io/ply.cpp
  src/io/off.cpp
  src/io/stl.cpp
  src/io/gltf.cpp
  src/io/images.cpp
  src/io/writers.cpp
  src/io/json_depth.cpp
  src/uri.cpp
  src/files.cpp
  src/validate.cpp
  src/cgal/self_intersections.cpp
  src/repair.cpp
  src/cgal/repair_cgal.cpp
  src/cgal/corefinement.cpp
  src/cgal/surface_mesh.cpp
  src/cgal/fidelity.cpp
  src/cgal/alpha_wrap.cpp
  src/sys/isolated.cpp
  src/gltf/glb.cpp
  src/gltf/scene_writer.cpp
  src/sweep_prune.cpp
  src/light_space.cpp
  src/occupied_intervals.cpp
  src/loop_caps.cpp
  src/winding_number.cpp
  src/prepared.cpp
  src/gltf/prepared_io.cpp
  src/adjacency.cpp
  src/silhouette.cpp
  src/convexity.cpp
  src/shadow_volume.cpp
  src/soup_volume.cpp
  src/closed_parts.cpp
  src/pieces.cpp
  src/shadow_proxy.cpp
  src/openmesh/decimate.cpp
  src/kd_split.cpp
  src/hierarchy.cpp
)
target_include_directories(geom PUBLIC include PRIVATE src ${STB_INCLUDE_DIR})
target_link_libraries(geom
  PUBLIC glm::glm
  PRIVATE shadowkit_warnings CGAL::CGAL OpenMeshCore OpenMeshTools TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json)
# Eigen: CGAL's hole fairing (repair --fair) solves a sparse system with it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(geom PRIVATE Eigen3::Eigen)
set_source_files_properties(src/cgal/repair_cgal.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
if(SHADOWKIT_SANITIZE)
  # The sanitizers are for shadowkit's own parsing, validation and repair code. CGAL's repair
  # templates under ASan+UBSan take over a quarter of an hour a unit to compile (and run
  # several times slower), so these units, which hold little but CGAL calls and run in child
  # processes anyway, are built without instrumentation.
  set_source_files_properties(src/cgal/repair_cgal.cpp src/cgal/corefinement.cpp
    src/cgal/surface_mesh.cpp src/cgal/fidelity.cpp src/cgal/alpha_wrap.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-O3")
endif()
