# wildocc_core: algorithms, data model and file I/O. No Qt widgets, no VTK.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
# libzip's CMake config on Debian 12 refers to /usr/bin/zipcmp, which libzip-dev
# does not ship; pkg-config finds the library without it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# The synthetic camera's JPEGs: libjpeg-turbo itself (camera_render.cpp says why not imgcodecs).
find_package(JPEG REQUIRED)
# binary_compressed PCD's LZF (liblzf-dev). PCL is not linked: its io library
# brings VTK into every program (formats/cloud_io.cpp).
find_package(liblzf REQUIRED)
# Open3D's Poisson: 2x faster than PCL's at depth 13 in half the memory, and it
# returns densities for trimming (MEASURED.md).
find_package(Open3D REQUIRED GLOBAL)
find_package(nanoflann REQUIRED GLOBAL)
# CGAL's Polygon_mesh_processing: the pieces of a trimmed mesh. Its own target,
# so CGAL's compile flags and its header cost stay on that one file.
find_package(CGAL 5.5 REQUIRED)

file(GLOB_RECURSE WILDOCC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# OFFOcc is its own pair of targets (LibTorch), below.
list(FILTER WILDOCC_CORE_SOURCES EXCLUDE REGEX "/offocc/")
list(FILTER WILDOCC_CORE_SOURCES EXCLUDE REGEX "/mesh_components.cpp$")
list(FILTER WILDOCC_CORE_SOURCES EXCLUDE REGEX "/open3d_poisson/")
add_library(wildocc_mesh_pieces STATIC pipeline/mesh_components.cpp)
set_target_properties(wildocc_mesh_pieces PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(wildocc_mesh_pieces PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wildocc_mesh_pieces PRIVATE CGAL::CGAL TBB::tbb)
add_library(wildocc_core STATIC ${WILDOCC_CORE_SOURCES})
set_target_properties(wildocc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(wildocc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(wildocc_core PRIVATE -Wall -Wextra)
target_link_libraries(wildocc_core
  PUBLIC Eigen3::Eigen wildocc_resources
  PRIVATE TBB::tbb yaml-cpp nlohmann_json::nlohmann_json PkgConfig::LIBZIP JPEG::JPEG liblzf::liblzf
          nanoflann::nanoflann wildocc_mesh_pieces ${CMAKE_DL_LIBS})

# Open3D's Poisson as a plugin, loaded at the first solve (core/common/
# plugin_library.h): linked into core, Open3D and its 17 VTK libraries were
# mapped by every program and `import wildocc` (issue 40).
include(GNUInstallDirs)
set(WILDOCC_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/wildocc)
add_library(wildocc_open3d_poisson MODULE pipeline/open3d_poisson/open3d_poisson.cpp)
set_target_properties(wildocc_open3d_poisson PROPERTIES OUTPUT_NAME wildocc_open3d_poisson
  LIBRARY_OUTPUT_DIRECTORY ${WILDOCC_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
target_include_directories(wildocc_open3d_poisson PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wildocc_open3d_poisson PRIVATE Eigen3::Eigen Open3D::Open3D)
install(TARGETS wildocc_open3d_poisson LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/wildocc COMPONENT wildocc)
target_compile_definitions(wildocc_core PRIVATE WILDOCC_BUILD_DIR="${PROJECT_BINARY_DIR}"
  WILDOCC_BUILD_PLUGIN_DIR="${WILDOCC_PLUGIN_DIR}" WILDOCC_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/wildocc"
  WILDOCC_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
# Whatever links core may reconstruct: the plugin is built with it.
add_dependencies(wildocc_core wildocc_open3d_poisson)

add_subdirectory(offocc)
set(WILDOCC_HAVE_TORCH ${WILDOCC_HAVE_TORCH} PARENT_SCOPE)
