# C tests of the core (one executable per core module) and Lua specs run by the bonelab program.

function(bonelab_c_test name)
  add_executable(${name} core/${name}.c)
  target_link_libraries(${name} PRIVATE bonelab_core)
  bonelab_target_options(${name})
  add_test(NAME core/${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(core/${name} PROPERTIES ENVIRONMENT
    "BONELAB_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;BONELAB_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
endfunction()

# A spec is a Lua script of plain asserts; it exits 77 to say "skipped" (data absent), with the reason.
function(bonelab_lua_spec name)
  add_test(NAME lua/${name} COMMAND bonelab ${CMAKE_CURRENT_SOURCE_DIR}/lua/${name}.lua
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lua/${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT
    "BONELAB_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;BONELAB_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
endfunction()

bonelab_c_test(test_mesh)
bonelab_lua_spec(mesh_spec)
bonelab_c_test(test_mesh_io)
bonelab_c_test(test_synth)
bonelab_lua_spec(synth_spec)
bonelab_lua_spec(dataset_spec)
bonelab_lua_spec(mesh_real_spec)

# The program: command line, REPL, help, man page (tests/program/CMakeLists.txt).
add_subdirectory(program)
bonelab_c_test(test_vec3)
bonelab_c_test(test_mesh_geometry)
bonelab_c_test(test_clock)
bonelab_c_test(test_arena)
bonelab_c_test(test_closest)
bonelab_c_test(test_hausdorff)
bonelab_lua_spec(hausdorff_spec)
bonelab_c_test(test_tffd)
bonelab_c_test(test_lattice)
bonelab_lua_spec(lattice_spec)
# scripts/bench/deform runs it: one t-FFD deform against the memory-bandwidth bound (not a test)
add_executable(bench_tffd core/bench_tffd.c)
target_link_libraries(bench_tffd PRIVATE bonelab_core)
bonelab_target_options(bench_tffd)
bonelab_c_test(test_regression)
bonelab_lua_spec(regression_spec)

bonelab_c_test(test_align)
bonelab_lua_spec(align_spec)
bonelab_lua_spec(align_real_spec)
bonelab_lua_spec(measure_spec)

if(BONELAB_FUZZ)
  add_subdirectory(fuzz)
endif()

# scripts/bench/load's programs: a binary STL generator and a timed loader (not tests)
add_executable(bench_gen_stl bench/bench_gen_stl.c)
target_link_libraries(bench_gen_stl PRIVATE ${MATH_LIBRARY})
bonelab_target_options(bench_gen_stl)
add_executable(bench_load bench/bench_load.c)
target_link_libraries(bench_load PRIVATE bonelab_core)
target_include_directories(bench_load PRIVATE ${PROJECT_SOURCE_DIR}/src/shim)
bonelab_target_options(bench_load)
bonelab_lua_spec(model_spec)
bonelab_lua_spec(model_real_spec)
bonelab_c_test(test_mesh_io_shared)
set_tests_properties(core/test_mesh_io_shared PROPERTIES SKIP_RETURN_CODE 77)
bonelab_lua_spec(mesh_io_spec)

# experiment: content keys, the rasterizer, tables, the grid end to end and its resumption after a kill
bonelab_c_test(test_sha256)
bonelab_c_test(test_render)
bonelab_lua_spec(report_table_spec)
bonelab_lua_spec(experiment_spec)
bonelab_lua_spec(experiment_e2e_spec)
bonelab_lua_spec(experiment_resume_spec)
