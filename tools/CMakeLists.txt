# The single shadowkit CLI: main.cpp walks the table in commands.cpp; one file per subcommand.
add_executable(shadowkit
  main.cpp
  commands.cpp
  check.cpp
  repair.cpp
  demo.cpp
)
target_include_directories(shadowkit PRIVATE . ${STB_INCLUDE_DIR})
target_link_libraries(shadowkit PRIVATE geom shadowkit_warnings CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
