# The single shadowkit CLI: main.cpp walks the table in commands.cpp; one file per subcommand.
add_executable(shadowkit
  main.cpp
  commands.cpp
  check.cpp
  input_files.cpp
  report.cpp
  repair.cpp
  demo.cpp
  scene.cpp
  prep.cpp
  info.cpp
  cli_util.cpp
)
target_include_directories(shadowkit PRIVATE . ${STB_INCLUDE_DIR})
target_link_libraries(shadowkit PRIVATE geom shadowkit_warnings CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_link_libraries(shadowkit PRIVATE samples)
# Commands that need libshadow (PNG I/O, the renderer) exist only when it is built.
if(SHADOWKIT_BUILD_RENDERER)
  target_sources(shadowkit PRIVATE compare.cpp)
  target_sources(shadowkit PRIVATE render.cpp)
  target_sources(shadowkit PRIVATE demo_render.cpp)
  target_sources(shadowkit PRIVATE bench.cpp)
  target_sources(shadowkit PRIVATE bench_frames.cpp)
  target_sources(shadowkit PRIVATE method_flags.cpp)
  target_sources(shadowkit PRIVATE view_flags.cpp)
  # Charts drawn into shadow::Image, a library of its own so tests/tools/plot_test links it.
  add_library(shadowkit_plot STATIC plot.cpp plot_font.cpp)
  target_include_directories(shadowkit_plot PUBLIC .)
  target_link_libraries(shadowkit_plot PUBLIC shadow PRIVATE shadowkit_warnings)
  target_link_libraries(shadowkit PRIVATE shadow shadowkit_plot)
  target_compile_definitions(shadowkit PRIVATE SHADOWKIT_HAVE_RENDERER=1)
endif()
