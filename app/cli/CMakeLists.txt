find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# What both executables share: the scaffolding (--threads, errors) and --grid / --ontology.
add_library(wildocc_cli_common STATIC cli_app.cpp cli_app.h cli_common.cpp commands.h)
target_link_libraries(wildocc_cli_common PUBLIC wildocc_core CLI11::CLI11 PRIVATE wildocc_version)
target_compile_options(wildocc_cli_common PRIVATE -Wall -Wextra)

# wildocc: every subcommand but OFFOcc's, which it hands to wildocc-offocc (offocc_commands.h).
add_executable(wildocc main.cpp cmd_synth.cpp cmd_info.cpp cmd_convert.cpp cmd_generate.cpp cmd_eval.cpp cmd_bench.cpp cmd_review.cpp)
target_link_libraries(wildocc PRIVATE wildocc_cli_common nlohmann_json::nlohmann_json)
target_compile_options(wildocc PRIVATE -Wall -Wextra)
# Only the shared libraries a symbol is taken from: PCL and VTK list dozens more.
target_link_options(wildocc PRIVATE -Wl,--as-needed)

if(TARGET wildocc_offocc)
  add_executable(wildocc-offocc main_offocc.cpp cmd_offocc.cpp)
  target_link_libraries(wildocc-offocc PRIVATE wildocc_cli_common wildocc_offocc)
  target_compile_options(wildocc-offocc PRIVATE -Wall -Wextra)
  add_dependencies(wildocc wildocc-offocc)  # `wildocc train` needs its helper built beside it
endif()

install(TARGETS wildocc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT wildocc)
if(TARGET wildocc-offocc)
  # Beside wildocc: the CLI runs it from its own folder (offocc_commands.h).
  install(TARGETS wildocc-offocc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT offocc)
endif()
