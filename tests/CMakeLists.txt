# QtTest suites registered with CTest. Core tests need QtCore + QtTest only;
# GUI tests run under Xvfb (see .ci/run).
find_package(Qt5 REQUIRED COMPONENTS Core Test)
set(CMAKE_AUTOMOC ON)

add_library(wildocc_test_support STATIC support/test_support.cpp support/test_support.h)
target_link_libraries(wildocc_test_support PUBLIC wildocc_core Qt5::Core Qt5::Test)

# QtTest aborts a test function after 5 minutes; a test has no time limit
# (a slow or loaded machine is not a failure), so every test of a folder gets
# a day. Called at the end of each tests CMakeLists.txt.
function(wildocc_lift_qtest_watchdog)
  get_property(names DIRECTORY PROPERTY TESTS)
  foreach(name ${names})
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT "QTEST_FUNCTION_TIMEOUT=86400000")
  endforeach()
endfunction()

# wildocc_add_test(NAME SOURCE [LIBS ...])
function(wildocc_add_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE wildocc_test_support ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "WILDOCC_CLI=$<TARGET_FILE:wildocc>;QT_QPA_PLATFORM=offscreen")
endfunction()

wildocc_add_test(test_ontology core/test_ontology.cpp)
wildocc_add_test(test_rellis_io core/test_rellis_io.cpp)
wildocc_add_test(test_kitti_tr core/test_kitti_tr.cpp)
wildocc_add_test(test_occupancy_formats core/test_occupancy_formats.cpp)
# test_cloud_io reads what PCL's own writers make in every encoding (ASCII,
# binary, LZF-compressed PCD), so it links PCL's io module.
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
wildocc_add_test(test_cloud_io core/test_cloud_io.cpp ${PCL_LIBRARIES})
target_include_directories(test_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
wildocc_add_test(test_synth core/test_synth.cpp)
wildocc_add_test(test_pipeline core/test_pipeline.cpp)
wildocc_add_test(test_voxelize core/test_voxelize.cpp)
wildocc_add_test(test_voxel_boundaries core/test_voxel_boundaries.cpp)
wildocc_add_test(test_mesh_classes core/test_mesh_classes.cpp)
wildocc_add_test(test_metrics core/test_metrics.cpp)
wildocc_add_test(test_eval_split core/test_eval_split.cpp)
wildocc_add_test(test_eval_variants core/test_eval_variants.cpp)
wildocc_add_test(test_real_data_checks core/test_real_data_checks.cpp)
wildocc_add_test(test_window_blocks core/test_window_blocks.cpp)
wildocc_add_test(test_unlabelled_returns core/test_unlabelled_returns.cpp)
wildocc_add_test(test_voxel_traversal core/test_voxel_traversal.cpp)
wildocc_add_test(test_masks core/test_masks.cpp)
wildocc_add_test(test_lidar_consistency core/test_lidar_consistency.cpp)
wildocc_add_test(test_mesh_pieces core/test_mesh_pieces.cpp)
wildocc_add_test(test_tile_seams core/test_tile_seams.cpp)
wildocc_add_test(test_sharding core/test_sharding.cpp)
add_dependencies(test_sharding wildocc)  # its concurrent parts are `wildocc generate --shard` processes
wildocc_add_test(test_config_hash core/test_config_hash.cpp)
wildocc_add_test(test_config_values core/test_config_values.cpp)
target_compile_definitions(test_config_values PRIVATE WILDOCC_CONFIG_DIR="${PROJECT_SOURCE_DIR}/resources/configs")
wildocc_add_test(test_voxel_geometry core/test_voxel_geometry.cpp)
wildocc_add_test(test_range_normals core/test_range_normals.cpp)
wildocc_add_test(test_grid_diff core/test_grid_diff.cpp)
wildocc_add_test(test_editing core/test_editing.cpp)
wildocc_add_test(test_edit_safety core/test_edit_safety.cpp)
wildocc_add_test(test_scan_locks core/test_scan_locks.cpp)
wildocc_add_test(test_review_merge core/test_review_merge.cpp)
add_dependencies(test_review_merge wildocc)  # `wildocc review merge` exits non-zero on a conflict
wildocc_add_test(test_dataset core/test_dataset.cpp)
# The OFFOcc dataset's part needs LibTorch's library (not its headers).
if(TARGET wildocc_offocc)
  wildocc_add_test(test_recorded_grids core/test_recorded_grids.cpp wildocc_offocc)
else()
  wildocc_add_test(test_recorded_grids core/test_recorded_grids.cpp)
endif()
wildocc_add_test(test_reliability core/test_reliability.cpp)
wildocc_add_test(test_cli cli/test_cli.cpp)
wildocc_add_test(test_cli_folders cli/test_cli_folders.cpp)
# --plot's PNGs, read back with QtGui; needs the wildocc-plot helper (the GUI build).
if(TARGET wildocc-plot)
  find_package(Qt5 REQUIRED COMPONENTS Gui)
  wildocc_add_test(test_cli_plots cli/test_cli_plots.cpp Qt5::Gui)
  add_dependencies(test_cli_plots wildocc wildocc-plot)
endif()
add_dependencies(test_cli_folders wildocc)
wildocc_add_test(test_release cli/test_release.cpp)
add_dependencies(test_release wildocc)
# Sharded generation on a single-node Slurm cluster started inside the test
# (tests/cluster/slurm_cluster.sh): as root, with slurm-wlm and munge installed.
add_test(NAME test_slurm_generate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm_generate.sh $<TARGET_FILE:wildocc>)
if(TARGET wildocc_offocc)  # two ranks of `wildocc train` under srun
  add_test(NAME test_slurm_train COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm_train.sh $<TARGET_FILE:wildocc>)
endif()
# One cluster at a time: both register the same node name.
set_tests_properties(test_slurm_generate PROPERTIES RESOURCE_LOCK slurm)
if(TARGET wildocc_offocc)
  set_tests_properties(test_slurm_train PROPERTIES RESOURCE_LOCK slurm)
endif()
add_dependencies(test_cli wildocc)
target_compile_definitions(test_cli PRIVATE WILDOCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the numpy reference scorer
# eval --mask all --rayiou against an independent numpy computation (issue 37).
# The Python module against the CLI and numpy (pytest; python3-pytest, python3-torch for its dataset part).
if(TARGET wildocc_python)
  add_test(NAME test_python_module COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                                           ${CMAKE_CURRENT_SOURCE_DIR}/python/test_wildocc_module.py)
  set_tests_properties(test_python_module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WILDOCC_CLI=$<TARGET_FILE:wildocc>;PYTHONDONTWRITEBYTECODE=1")
endif()
add_test(NAME test_eval_numpy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_eval.py $<TARGET_FILE:wildocc>
                                      ${CMAKE_CURRENT_BINARY_DIR}/check_eval)
if(TARGET wildocc_offocc)
  wildocc_add_test(test_offocc core/test_offocc.cpp wildocc_offocc wildocc_offocc_model)
endif()

if(WILDOCC_BUILD_GUI)
  add_subdirectory(gui)
endif()
add_subdirectory(bench)
add_subdirectory(fuzz)  # the libFuzzer harnesses, or (ordinary build) their corpus replays
wildocc_lift_qtest_watchdog()
