find_package(CLI11 REQUIRED)
add_executable(wildocc-render main.cpp)
target_link_libraries(wildocc-render PRIVATE wildocc_widgets CLI11::CLI11)
target_compile_definitions(wildocc-render PRIVATE WILDOCC_VERSION="${PROJECT_VERSION}")
