find_package(CLI11 REQUIRED)
add_executable(wildocc-render main.cpp)
# wildocc_offscreen before the widgets: libOSMesa must precede libGL/libOpenGL
# among the executable's libraries (widgets/offscreen/osmesa_context.cpp).
target_link_libraries(wildocc-render PRIVATE wildocc_offscreen wildocc_widgets CLI11::CLI11 wildocc_version)
# GLEW's loader is taken over by the executable's own glXGetProcAddressARB.
target_link_options(wildocc-render PRIVATE "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
                    "LINKER:--export-dynamic-symbol=glXGetProcAddress")
install(TARGETS wildocc-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT wildocc)
