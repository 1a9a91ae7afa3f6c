# Sanitizer and fuzzing builds (docs/reliability.md).
#
#   WILDOCC_SANITIZE        comma-separated -fsanitize= list, e.g. "address,undefined";
#                           empty (the default) builds without sanitizers.
#   WILDOCC_BUILD_FUZZERS   the libFuzzer harnesses of tests/fuzz (clang only). Every
#                           target is then compiled with -fsanitize=fuzzer-no-link, so
#                           the coverage the fuzzer steers by reaches into wildocc_core;
#                           only the harnesses link libFuzzer itself.
#
# The flags are set for the whole tree (before core/, app/, tests/ are added) so
# that the library, the CLI and the tests agree on the instrumented ABI.

set(WILDOCC_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
option(WILDOCC_BUILD_FUZZERS "Build the libFuzzer harnesses (tests/fuzz); needs clang" OFF)

if(WILDOCC_SANITIZE)
  message(STATUS "wildocc: sanitizers ${WILDOCC_SANITIZE}")
  add_compile_options(-fsanitize=${WILDOCC_SANITIZE} -fno-omit-frame-pointer -fno-optimize-sibling-calls)
  add_link_options(-fsanitize=${WILDOCC_SANITIZE})
  if(WILDOCC_SANITIZE MATCHES "undefined")
    # A UBSan report stops the program (and fails the test) instead of scrolling by.
    add_compile_options(-fno-sanitize-recover=undefined)
    add_link_options(-fno-sanitize-recover=undefined)
  endif()
endif()

if(WILDOCC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WILDOCC_BUILD_FUZZERS needs clang (libFuzzer); configure with the 'fuzz' or 'asan' preset")
  endif()
  if(NOT WILDOCC_SANITIZE MATCHES "address")
    message(WARNING "WILDOCC_BUILD_FUZZERS without WILDOCC_SANITIZE=address,undefined finds only crashes")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# LibTorch's headers (Debian 12's libtorch-dev) do not compile with clang-14 as
# C++20: libstdc++ 12's constexpr std::vector needs c10::IValue complete where
# ATen/core/List.h has only declared it ("arithmetic on a pointer to an
# incomplete type 'c10::IValue'"). They compile as C++17, and so does every
# source that includes them, so under that clang those targets are built as
# C++17 (they link with the C++20 rest: libstdc++'s ABI is the same).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 15)
  function(wildocc_torch_targets_as_cxx17)
    foreach(target wildocc_offocc_model wildocc_offocc test_offocc bench_offocc fuzz_checkpoint_json fuzz_torchscript_json)
      if(TARGET ${target})
        set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
      endif()
    endforeach()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL wildocc_torch_targets_as_cxx17)
endif()
