# libgeom: pure geometry, no OpenGL. CGAL and OpenMesh stay inside src/cgal and src/openmesh.
add_library(geom STATIC
  src/mesh.cpp
  src/scene.cpp
  src/weld.cpp
  src/io/io.cpp
  src/validate.cpp
  src/repair.cpp
)
target_include_directories(geom PUBLIC include PRIVATE src)
target_link_libraries(geom
  PUBLIC glm::glm
  PRIVATE shadowkit_warnings CGAL::CGAL OpenMeshCore OpenMeshTools TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json)
