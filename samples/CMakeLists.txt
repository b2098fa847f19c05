# Procedural sample scenes (issue 4): the papers' test scenes as plain functions, one table.
add_library(samples STATIC
  src/shapes.cpp
  src/registry.cpp
  src/cubes.cpp
  src/cage.cpp
  src/tree.cpp
  src/corridor.cpp
  src/robots.cpp
  src/knot.cpp
  src/figures.cpp
  src/lattice.cpp
  src/foliage.cpp
)
target_include_directories(samples PUBLIC include PRIVATE src)
target_link_libraries(samples PUBLIC geom PRIVATE shadowkit_warnings)
