find_package(CLI11 REQUIRED)
add_executable(wildocc-render main.cpp)
target_link_libraries(wildocc-render PRIVATE wildocc_widgets CLI11::CLI11 wildocc_version)
install(TARGETS wildocc-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT wildocc)
