# OFFOcc (paper §IV) on LibTorch, when libtorch-dev is installed.
#   wildocc_offocc_model: the network and its losses; LibTorch + the standard
#     library only (model/CMakeLists.txt also builds it on its own, against the
#     LibTorch of a PyTorch install).
#   wildocc_offocc_data: its samples as plain arrays (dataset.h) and its
#     config, without LibTorch: the Python module's OccupancyDataset uses it
#     (`import wildocc` loads no LibTorch), and wildocc_offocc on top.
#   wildocc_offocc: training, inference, checkpoints (needs wildocc_core).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(wildocc_offocc_data STATIC offocc_config.cpp offocc_config.h dataset.cpp dataset.h offocc_plugin.cpp offocc_plugin.h)
target_link_libraries(wildocc_offocc_data PUBLIC wildocc_core PRIVATE TBB::tbb ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(wildocc_offocc_data SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(wildocc_offocc_data PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(Torch QUIET GLOBAL)
if(NOT Torch_FOUND)
  message(STATUS "LibTorch not found: OFFOcc (train, infer) is left out; install libtorch-dev")
  return()
endif()
add_subdirectory(model)
add_library(wildocc_offocc STATIC checkpoint_set.cpp checkpoint_set.h checkpoint_weights.cpp checkpoint_weights.h offocc_engine.cpp offocc_engine.h
  torchscript_model.cpp torchscript_model.h baselines.cpp baselines.h distributed.cpp distributed.h
  distributed_training.cpp distributed_training.h training_starts.cpp training_starts.h)
target_link_libraries(wildocc_offocc PUBLIC wildocc_core wildocc_offocc_data PRIVATE wildocc_offocc_model torch TBB::tbb ${OpenCV_LIBS}
  nlohmann_json::nlohmann_json)
target_include_directories(wildocc_offocc SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(wildocc_offocc PUBLIC WILDOCC_HAVE_TORCH=1)
set_target_properties(wildocc_offocc wildocc_offocc_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Inference for the studio as a plugin (offocc_plugin.h): the studio links no
# LibTorch, which took 0.55 s of its start-up. The static libraries' symbols
# stay inside it (--exclude-libs), so none of them can stand in for the
# program's own copies.
add_library(wildocc_offocc_plugin MODULE plugin/offocc_plugin.cpp)
set_target_properties(wildocc_offocc_plugin PROPERTIES OUTPUT_NAME wildocc_offocc_plugin
  LIBRARY_OUTPUT_DIRECTORY ${WILDOCC_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
target_link_libraries(wildocc_offocc_plugin PRIVATE wildocc_offocc)
target_link_options(wildocc_offocc_plugin PRIVATE -Wl,--exclude-libs,ALL)
install(TARGETS wildocc_offocc_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/wildocc COMPONENT offocc)
set(WILDOCC_HAVE_TORCH ON PARENT_SCOPE)
