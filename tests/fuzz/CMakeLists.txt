# libFuzzer harnesses, one per reader of wildocc_core (docs/reliability.md).
# Built when WILDOCC_BUILD_FUZZERS is on (the asan / asan-core / fuzz presets):
# every target of the tree is then compiled with -fsanitize=fuzzer-no-link
# (cmake/Sanitizers.cmake); the harnesses alone link libFuzzer.
#   tests/fuzz/run.sh SECONDS     fuzz each harness for SECONDS on a copy of its corpus
#   ctest -R '^fuzz_'             the smoke test: each harness for a few seconds
#   make_corpus OUT               regenerate the seed corpora (tests/fuzz/corpus)

add_library(wildocc_fuzz_support STATIC fuzz_support.cpp fuzz_support.h)
target_link_libraries(wildocc_fuzz_support PUBLIC wildocc_core)

set(WILDOCC_FUZZERS
  fuzz_scan_bin fuzz_scan_label fuzz_poses fuzz_calib_txt fuzz_camera_info fuzz_transforms_yaml fuzz_vel2os1_yaml
  fuzz_grid_yaml fuzz_ontology fuzz_gt_config fuzz_npy fuzz_occupancy_npy fuzz_npz fuzz_occ3d fuzz_semantickitti
  fuzz_ply_cloud fuzz_ply_mesh fuzz_pcd fuzz_edit_history fuzz_journal fuzz_review_progress fuzz_split_list)
if(TARGET wildocc_offocc)
  add_library(wildocc_fuzz_offocc STATIC offocc_fixture.cpp offocc_fixture.h)
  target_link_libraries(wildocc_fuzz_offocc PUBLIC wildocc_fuzz_support wildocc_offocc)
  list(APPEND WILDOCC_FUZZERS fuzz_checkpoint_json fuzz_torchscript_json)
endif()

# The ordinary build (gcc, no libFuzzer): one fuzz_replay program holding
# every harness, and a replay_<harness> test per corpus folder, so the seeds
# and every kept finding (corpus/*/regression-*) run in the normal suite.
if(NOT WILDOCC_BUILD_FUZZERS)
  set(table "#include \"tests/fuzz/replay_table.h\"\n#include <string_view>\n")
  set(rows "")
  foreach(name IN LISTS WILDOCC_FUZZERS)
    string(APPEND table "extern \"C\" int wildocc_fuzz_${name}(const uint8_t*, size_t);\n")
    string(APPEND rows "    {\"${name}\", wildocc_fuzz_${name}},\n")
    set_source_files_properties(${name}.cpp PROPERTIES COMPILE_DEFINITIONS "LLVMFuzzerTestOneInput=wildocc_fuzz_${name}")
  endforeach()
  string(APPEND table "namespace wildocc::fuzz {\nconst Entry* find_entry(std::string_view name) {\n  static const Entry entries[] = {\n${rows}  };\n"
         "  for (const Entry& e : entries) if (name == e.name) return &e;\n  return nullptr;\n}\n}  // namespace wildocc::fuzz\n")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/replay_table.cpp CONTENT "${table}")
  list(TRANSFORM WILDOCC_FUZZERS APPEND .cpp OUTPUT_VARIABLE harness_sources)
  add_executable(fuzz_replay replay_main.cpp replay_table.h ${CMAKE_CURRENT_BINARY_DIR}/replay_table.cpp ${harness_sources})
  target_link_libraries(fuzz_replay PRIVATE wildocc_fuzz_support)
  if(TARGET wildocc_fuzz_offocc)
    target_link_libraries(fuzz_replay PRIVATE wildocc_fuzz_offocc wildocc_offocc_model torch)
  endif()
  foreach(name IN LISTS WILDOCC_FUZZERS)
    add_test(NAME replay_${name} COMMAND fuzz_replay ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(replay_${name} PROPERTIES LABELS fuzz-replay)
  endforeach()
  return()
endif()

# Seconds each harness fuzzes in the CTest smoke test.
set(WILDOCC_FUZZ_SMOKE_SECONDS 4 CACHE STRING "Seconds of fuzzing per harness in the fuzz_* smoke tests")

add_custom_target(wildocc_fuzzers)
foreach(name IN LISTS WILDOCC_FUZZERS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE wildocc_fuzz_support)
  if(name MATCHES "^fuzz_(checkpoint|torchscript)_json$")
    target_link_libraries(${name} PRIVATE wildocc_fuzz_offocc wildocc_offocc_model torch)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(wildocc_fuzzers ${name})
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --smoke ${WILDOCC_FUZZ_SMOKE_SECONDS} ${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300
                       ENVIRONMENT "WILDOCC_FUZZ_BUILD=${PROJECT_BINARY_DIR}")
endforeach()

# The seed generator: an ordinary program (libFuzzer's main is not linked).
add_executable(make_corpus make_corpus.cpp)
target_link_libraries(make_corpus PRIVATE wildocc_fuzz_support)
target_compile_definitions(make_corpus PRIVATE WILDOCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET wildocc_offocc)
  target_link_libraries(make_corpus PRIVATE wildocc_offocc)
endif()
add_dependencies(wildocc_fuzzers make_corpus)
