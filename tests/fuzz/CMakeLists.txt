# libFuzzer targets (BONELAB_FUZZ=ON, clang: scripts/setup makes build-fuzz). The core and shim libraries
# are built with the fuzzer's coverage and ASan+UBSan in this configuration (bonelab_target_options), and
# the target links them: a new source of the core is in the fuzz build as soon as it is in the library.
# OpenMesh itself is the system's library: not instrumented, so its crashes and allocations are seen but
# not its coverage.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BONELAB_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

add_executable(fuzz_load fuzz_load.c)
target_link_libraries(fuzz_load PRIVATE bonelab_core)
bonelab_target_options(fuzz_load)
target_compile_options(fuzz_load PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_load PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_load PROPERTIES LINKER_LANGUAGE CXX)

# A short run over the seeds, so that the target builds and runs in CI (scripts/test runs it in
# build-fuzz); a long campaign is run by hand (fuzz_load.c says how). Each format gets its share of the
# runs, and the target checks the values of what loads, not only that nothing crashes.
# The corpus it grows goes to a folder of the build (libFuzzer writes to the first folder it is given),
# never to the seeds; the fuzz regression inputs of tests/data/fuzz are seeds too.
foreach(format stl ply obj off)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${format})
  add_test(NAME fuzz/load_${format}
           COMMAND sh -c "rm -rf '${corpus}' && mkdir '${corpus}' && exec \"$0\" \"$@\"" $<TARGET_FILE:fuzz_load>
                   -runs=20000 -seed=1 -rss_limit_mb=2048 -timeout=10 -max_len=4096
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${corpus}
                   ${CMAKE_CURRENT_SOURCE_DIR}/seeds ${PROJECT_SOURCE_DIR}/tests/data/fuzz)
  set_tests_properties(fuzz/load_${format} PROPERTIES ENVIRONMENT "BONELAB_FUZZ_FORMAT=${format}" TIMEOUT 300)
endforeach()
