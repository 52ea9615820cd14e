# The programs that scripts/bench/ runs beside their peers (not tests: benchmarks check speed, tests values).

# scripts/bench/deform: one t-FFD deform against the memory-bandwidth bound
add_executable(bench_tffd bench_tffd.c)
target_link_libraries(bench_tffd PRIVATE bonelab_core)
bonelab_target_options(bench_tffd)

# scripts/bench/load's programs: a binary STL generator and a timed loader (not tests)
add_executable(bench_gen_stl bench_gen_stl.c)
target_link_libraries(bench_gen_stl PRIVATE ${MATH_LIBRARY})
bonelab_target_options(bench_gen_stl)
add_executable(bench_load bench_load.c)
target_link_libraries(bench_load PRIVATE bonelab_core)
target_include_directories(bench_load PRIVATE ${PROJECT_SOURCE_DIR}/src/shim)
bonelab_target_options(bench_load)

# scripts/bench/geodesic's driver: resampling, then fast marching, Dijkstra and the heat method timed
add_executable(bench_geodesic bench_geodesic.c)
target_link_libraries(bench_geodesic PRIVATE bonelab_core)
target_include_directories(bench_geodesic PRIVATE ${PROJECT_SOURCE_DIR}/src/shim)
bonelab_target_options(bench_geodesic)
