find_package(Qt5 REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)
# The studio's window and its parts (everything here but main.cpp); the
# folders are its architecture: actions/, session/, layers/, panels/, jobs/.
file(GLOB_RECURSE WILDOCC_STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(REMOVE_ITEM WILDOCC_STUDIO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(wildocc_studio_ui STATIC ${WILDOCC_STUDIO_SOURCES})
target_link_libraries(wildocc_studio_ui PUBLIC wildocc_widgets)
target_include_directories(wildocc_studio_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(wildocc_studio_ui PRIVATE -Wall -Wextra)
add_executable(wildocc-studio main.cpp)
target_link_libraries(wildocc-studio PRIVATE wildocc_studio_ui)
target_link_libraries(wildocc_studio_ui PRIVATE wildocc_version)
target_link_libraries(wildocc-studio PRIVATE wildocc_version)
install(TARGETS wildocc-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT studio)
# OFFOcc runs in its plugin (core/offocc/offocc_plugin.h), built beside the
# studio when LibTorch is there; the studio itself links no LibTorch.
target_link_libraries(wildocc_studio_ui PUBLIC wildocc_offocc_data)
if(TARGET wildocc_offocc_plugin)
  add_dependencies(wildocc_studio_ui wildocc_offocc_plugin)
endif()
