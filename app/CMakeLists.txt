add_subdirectory(cli)
if(WILDOCC_BUILD_GUI)
  add_subdirectory(studio)
endif()
