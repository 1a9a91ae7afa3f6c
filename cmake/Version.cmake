# The version and the git revision every executable prints (--version, the
# studio's About): PROJECT_VERSION and `git describe`, written at configure
# time into generated/wildocc_version.h (a tree without git says "unknown").
find_package(Git QUIET)
set(WILDOCC_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE WILDOCC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT WILDOCC_GIT_REVISION)
    set(WILDOCC_GIT_REVISION "unknown")
  endif()
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/wildocc_version.h.in ${PROJECT_BINARY_DIR}/generated/wildocc_version.h @ONLY)
add_library(wildocc_version INTERFACE)
target_include_directories(wildocc_version INTERFACE ${PROJECT_BINARY_DIR}/generated)
