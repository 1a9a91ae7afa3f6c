# Benchmarks: programs that print figures (not tests; no time limits).
add_executable(bench_rellis_io bench_rellis_io.cpp)
target_link_libraries(bench_rellis_io PRIVATE wildocc_core)
