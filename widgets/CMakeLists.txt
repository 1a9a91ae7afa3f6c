# wildocc_widgets: Qt5 + VTK views fed from core data. They show and pick;
# core does the work.
find_package(Qt5 REQUIRED COMPONENTS Widgets)
find_package(MPI COMPONENTS C)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel RenderingCore RenderingOpenGL2 InteractionStyle GUISupportQt IOImage)
set(CMAKE_AUTOMOC ON)
file(GLOB_RECURSE WILDOCC_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
# offscreen/ is its own library: only wildocc-render links OSMesa (see there).
list(FILTER WILDOCC_WIDGETS_SOURCES EXCLUDE REGEX "/offscreen/")
add_library(wildocc_widgets STATIC ${WILDOCC_WIDGETS_SOURCES})
target_link_libraries(wildocc_widgets PUBLIC wildocc_core Qt5::Widgets PRIVATE ${VTK_LIBRARIES})
target_compile_options(wildocc_widgets PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS wildocc_widgets MODULES ${VTK_LIBRARIES})
add_subdirectory(offscreen)
