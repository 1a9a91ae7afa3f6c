# Resources are data files; the default ontology is also compiled into the core
# library so the binaries work from any directory.
set(WILDOCC_DEFAULT_ONTOLOGY ${CMAKE_CURRENT_SOURCE_DIR}/ontology/rellis3d.yaml)
set(WILDOCC_EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_resources.cpp)
add_custom_command(
  OUTPUT ${WILDOCC_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${WILDOCC_DEFAULT_ONTOLOGY} -DOUTPUT=${WILDOCC_EMBEDDED_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${WILDOCC_DEFAULT_ONTOLOGY} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding the default ontology")
add_library(wildocc_resources STATIC ${WILDOCC_EMBEDDED_CPP})
set_target_properties(wildocc_resources PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(wildocc_resources PUBLIC
  WILDOCC_RESOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
