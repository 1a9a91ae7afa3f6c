find_package(CLI11 REQUIRED)
add_executable(wildocc main.cpp cmd_synth.cpp cmd_info.cpp cmd_convert.cpp cmd_generate.cpp cmd_eval.cpp cmd_bench.cpp)
target_link_libraries(wildocc PRIVATE wildocc_core CLI11::CLI11)
target_compile_options(wildocc PRIVATE -Wall -Wextra)
