# wildocc_offscreen: rendering with no X server (EGL or OSMesa contexts driving
# VTK). A library of its own because linking OSMesa changes where the process's
# OpenGL 1.1 calls go (osmesa_context.cpp): only wildocc-render takes it; the
# studio keeps GLVND's libGL for its GLX windows.
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(GLEW REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(wildocc_offscreen STATIC offscreen_window.cpp offscreen_window.h gl_context.h egl_context.cpp osmesa_context.cpp)
# OSMesa first: its OpenGL entry points must come before GLVND's in the
# executable's library order.
target_link_libraries(wildocc_offscreen PUBLIC PkgConfig::OSMESA wildocc_core PRIVATE ${VTK_LIBRARIES} OpenGL::EGL GLEW::GLEW ${CMAKE_DL_LIBS})
target_compile_options(wildocc_offscreen PRIVATE -Wall -Wextra)
