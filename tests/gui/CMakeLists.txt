# GUI tests: real widgets under Xvfb with Mesa's software OpenGL.
find_package(Qt5 REQUIRED COMPONENTS Widgets Test)
add_executable(test_studio test_studio.cpp)
target_link_libraries(test_studio PRIVATE wildocc_studio_ui wildocc_test_support Qt5::Test)
add_test(NAME test_studio COMMAND test_studio)
# Needs a real X display (Xvfb in CI): Qt's offscreen platform renders VTK grey.
set_tests_properties(test_studio PROPERTIES LABELS gui)

add_executable(test_screenshots test_screenshots.cpp)
target_link_libraries(test_screenshots PRIVATE wildocc_widgets wildocc_test_support Qt5::Test)
target_compile_definitions(test_screenshots PRIVATE WILDOCC_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/references")
add_test(NAME test_screenshots COMMAND test_screenshots)
set_tests_properties(test_screenshots PROPERTIES LABELS gui)

# No X at all: the test removes DISPLAY before starting wildocc-render.
add_executable(test_render_nox test_render_nox.cpp)
target_link_libraries(test_render_nox PRIVATE wildocc_test_support Qt5::Gui)
target_compile_definitions(test_render_nox PRIVATE WILDOCC_RENDER="$<TARGET_FILE:wildocc-render>")
add_dependencies(test_render_nox wildocc-render)
add_test(NAME test_render_nox COMMAND test_render_nox)
