# libFuzzer targets (BONELAB_FUZZ=ON, clang). The loader's sources are compiled again here with the fuzzer's
# coverage instrumentation and ASan, rather than instrumenting every target of the build. OpenMesh itself is
# the system's library: not instrumented, so its crashes and allocations are seen but not its coverage.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BONELAB_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

set(src ${PROJECT_SOURCE_DIR}/src)
add_executable(fuzz_load
  fuzz_load.c
  ${src}/core/mesh.c
  ${src}/core/mesh_io.c
  ${src}/core/mesh_stl.c
  ${src}/core/mesh_precheck.c
  ${src}/core/mesh_vtp.c
  ${src}/core/colormap.c
  ${src}/shim/meshio.cpp
)
target_include_directories(fuzz_load PRIVATE ${src}/core ${src}/shim)
target_compile_options(fuzz_load PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(fuzz_load PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_load PRIVATE OpenMeshCore ${MATH_LIBRARY})
