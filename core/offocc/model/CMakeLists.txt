# The OFFOcc network alone: LibTorch and the standard library. Builds inside
# this project or on its own (cmake -S core/offocc/model -DCMAKE_PREFIX_PATH=
# $(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)')).
cmake_minimum_required(VERSION 3.18)
if(NOT PROJECT_NAME)
  project(wildocc_offocc_model CXX)
  set(CMAKE_CXX_STANDARD 20)
  find_package(Torch REQUIRED)
endif()
add_library(wildocc_offocc_model STATIC offocc_model.cpp offocc_model.h losses.cpp losses.h)
# The sources include "core/offocc/..." from the repository root.
target_include_directories(wildocc_offocc_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../..)
target_link_libraries(wildocc_offocc_model PUBLIC torch)
set_target_properties(wildocc_offocc_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
