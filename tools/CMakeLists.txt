# The single shadowkit CLI: main.cpp walks the table in commands.cpp; one file per subcommand.
include(GNUInstallDirs)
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
  target_sources(shadowkit PRIVATE bench.cpp bench_common.cpp bench_view.cpp bench_orbit.cpp
    bench_figures.cpp bench_frames.cpp)
  target_sources(shadowkit PRIVATE method_flags.cpp)
  target_sources(shadowkit PRIVATE view_flags.cpp)
  target_link_libraries(shadowkit PRIVATE shadow)
  # bench's figures come from plot_bench.py (matplotlib): installed to share/shadowkit, and
  # found there relative to the installed executable, or in this folder from the build tree.
  file(RELATIVE_PATH plot_script_from_bin_dir "${CMAKE_INSTALL_FULL_BINDIR}"
    "${CMAKE_INSTALL_FULL_DATADIR}/shadowkit/plot_bench.py")
  configure_file(plot_script_path.hpp.in plot_script_path.hpp @ONLY)
  target_include_directories(shadowkit PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  install(PROGRAMS plot_bench.py DESTINATION ${CMAKE_INSTALL_DATADIR}/shadowkit)
  target_compile_definitions(shadowkit PRIVATE SHADOWKIT_HAVE_RENDERER=1)
endif()
install(TARGETS shadowkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
