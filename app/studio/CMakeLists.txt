find_package(Qt5 REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)
add_library(wildocc_studio_ui STATIC main_window.cpp main_window.h screenshot.cpp screenshot.h
  label_editor.cpp label_editor.h edit_tools.cpp edit_tools.h)
target_link_libraries(wildocc_studio_ui PUBLIC wildocc_widgets)
target_include_directories(wildocc_studio_ui PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(wildocc-studio main.cpp)
target_link_libraries(wildocc-studio PRIVATE wildocc_studio_ui)
