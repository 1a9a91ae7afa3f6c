# Benchmarks: programs that print figures (not tests; no time limits).
add_executable(bench_rellis_io bench_rellis_io.cpp)
target_link_libraries(bench_rellis_io PRIVATE wildocc_core)
if(WILDOCC_BUILD_GUI)
  find_package(Qt5 REQUIRED COMPONENTS Widgets Test)
  add_executable(bench_render bench_render.cpp)
  target_link_libraries(bench_render PRIVATE wildocc_widgets Qt5::Test)
endif()
