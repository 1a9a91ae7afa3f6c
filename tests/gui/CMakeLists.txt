# GUI tests: real widgets under Xvfb with Mesa's software OpenGL.
find_package(Qt5 REQUIRED COMPONENTS Widgets Test)
add_executable(test_studio test_studio.cpp)
target_link_libraries(test_studio PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_studio COMMAND test_studio)
# Needs a real X display (Xvfb in CI): Qt's offscreen platform renders VTK grey.
set_tests_properties(test_studio PROPERTIES LABELS gui)

# A review campaign through the real window (issue 39).
add_executable(test_review_campaign test_review_campaign.cpp)
target_link_libraries(test_review_campaign PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_review_campaign COMMAND test_review_campaign)
set_tests_properties(test_review_campaign PROPERTIES LABELS gui)

# Memory bounded by what is edited (issue 38).
add_executable(test_studio_memory test_studio_memory.cpp)
target_link_libraries(test_studio_memory PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_studio_memory COMMAND test_studio_memory)
set_tests_properties(test_studio_memory PROPERTIES LABELS gui)

add_executable(test_screenshots test_screenshots.cpp)
target_link_libraries(test_screenshots PRIVATE wildocc_widgets wildocc_test_support Qt5::Test)
target_compile_definitions(test_screenshots PRIVATE WILDOCC_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/references")
add_test(NAME test_screenshots COMMAND test_screenshots)
set_tests_properties(test_screenshots PROPERTIES LABELS gui)

# No X at all: the test removes DISPLAY before starting wildocc-render, once
# per OpenGL context (EGL, OSMesa), against test_screenshots' reference.
add_executable(test_render_nox test_render_nox.cpp)
target_link_libraries(test_render_nox PRIVATE wildocc_test_support Qt5::Gui Qt5::Test)
target_compile_definitions(test_render_nox PRIVATE WILDOCC_RENDER="$<TARGET_FILE:wildocc-render>"
                                                   WILDOCC_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/references")
add_dependencies(test_render_nox wildocc-render)
add_test(NAME test_render_nox COMMAND test_render_nox)

# Label editing: real widgets driven by mouse and keys, and a studio child
# process killed mid-edit and mid-save.
add_executable(studio_edit_child studio_edit_child.cpp)
target_link_libraries(studio_edit_child PRIVATE wildocc_studio_ui)
add_executable(test_label_editing test_label_editing.cpp)
target_link_libraries(test_label_editing PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
target_compile_definitions(test_label_editing PRIVATE WILDOCC_EDIT_CHILD="$<TARGET_FILE:studio_edit_child>")
add_dependencies(test_label_editing studio_edit_child)
add_test(NAME test_label_editing COMMAND test_label_editing)
set_tests_properties(test_label_editing PROPERTIES LABELS gui)

# Every tool edits only what the view shows (hidden classes, z-slice, clipping
# box, locks); the eyedropper; accepting OFFOcc's prediction.
add_executable(test_edit_visibility test_edit_visibility.cpp)
target_link_libraries(test_edit_visibility PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_edit_visibility COMMAND test_edit_visibility)
set_tests_properties(test_edit_visibility PROPERTIES LABELS gui)

# OFFOcc's overlay in the studio (the Run OFFOcc part needs LibTorch).
add_executable(test_offocc_overlay test_offocc_overlay.cpp)
target_link_libraries(test_offocc_overlay PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
if(TARGET wildocc_offocc)  # it trains the checkpoint the studio's run (the OFFOcc plugin) then uses
  target_link_libraries(test_offocc_overlay PRIVATE wildocc_offocc)
endif()
target_compile_definitions(test_offocc_overlay PRIVATE WILDOCC_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/references")
add_test(NAME test_offocc_overlay COMMAND test_offocc_overlay)
set_tests_properties(test_offocc_overlay PROPERTIES LABELS gui)

# A download laid out as the release's zips unpack: help with no display, the
# sequence chooser of a dataset root, the published labels drawn as ours.
add_executable(test_release_studio test_release_studio.cpp)
target_link_libraries(test_release_studio PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
target_compile_definitions(test_release_studio PRIVATE WILDOCC_STUDIO="$<TARGET_FILE:wildocc-studio>"
                                                       WILDOCC_RENDER="$<TARGET_FILE:wildocc-render>")
add_dependencies(test_release_studio wildocc-studio wildocc-render)
add_test(NAME test_release_studio COMMAND test_release_studio)
set_tests_properties(test_release_studio PROPERTIES LABELS gui)

# The faults of a labeller's day through the real window (docs/studio.md).
add_executable(test_studio_faults test_studio_faults.cpp studio_driver.h)
target_link_libraries(test_studio_faults PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
target_compile_definitions(test_studio_faults PRIVATE WILDOCC_SCREENSHOT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME test_studio_faults COMMAND test_studio_faults)
set_tests_properties(test_studio_faults PROPERTIES LABELS gui)

# No path loses a labeller's work (issue 34): each fault through the real window, files checked on disk.
add_executable(test_work_kept test_work_kept.cpp studio_driver.h)
target_link_libraries(test_work_kept PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_work_kept COMMAND test_work_kept)
set_tests_properties(test_work_kept PROPERTIES LABELS gui)

# SceneLayers' chunked voxel faces across edits and brush strokes (no rendering).
add_executable(test_scene_layers test_scene_layers.cpp)
target_link_libraries(test_scene_layers PRIVATE wildocc_widgets wildocc_test_support Qt5::Test)
add_test(NAME test_scene_layers COMMAND test_scene_layers)
# configure_opengl_surface keeps a frame's freed blocks on the heap (page faults counted; no display).
add_executable(test_render_heap test_render_heap.cpp)
target_link_libraries(test_render_heap PRIVATE wildocc_widgets Qt5::Test)
add_test(NAME test_render_heap COMMAND test_render_heap)
# The studio's scan cache and read-ahead (no display).
add_executable(test_scan_cache test_scan_cache.cpp)
target_link_libraries(test_scan_cache PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_scan_cache COMMAND test_scan_cache)
wildocc_lift_qtest_watchdog()

# packaging/make-doc-images.sh runs and writes every picture the docs link to (issue 42).
add_test(NAME test_doc_images COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_images.sh ${PROJECT_BINARY_DIR})
set_tests_properties(test_doc_images PROPERTIES LABELS gui)
