# wildocc-plot: the CLI's charts with Qt's painter, run by `wildocc` so that the CLI itself links no
# Qt. Built beside the CLI; in the wildocc package under /usr/libexec/wildocc.
find_package(Qt5 REQUIRED COMPONENTS Gui)
find_package(nlohmann_json REQUIRED)
add_executable(wildocc-plot main.cpp charts.cpp charts.h)
target_link_libraries(wildocc-plot PRIVATE wildocc_core Qt5::Gui nlohmann_json::nlohmann_json)
target_compile_options(wildocc-plot PRIVATE -Wall -Wextra)
target_link_options(wildocc-plot PRIVATE -Wl,--as-needed)
set_target_properties(wildocc-plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app/cli)
# A helper the CLI runs, not a command: /usr/libexec/wildocc (cli_common.cpp looks there).
install(TARGETS wildocc-plot RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/wildocc COMPONENT wildocc)
add_dependencies(wildocc wildocc-plot)  # --plot runs it from beside the CLI
