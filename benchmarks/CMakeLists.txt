# Google Benchmark kernels. Benchmarks are measured, not timed tests: results go to RESULTS.md.
add_executable(bench_eos bench_eos.cpp)
target_link_libraries(bench_eos PRIVATE eoslab benchmark::benchmark r3d_options)
add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE r3d benchmark::benchmark r3d_options r3d_native)
add_executable(bench_particles bench_particles.cpp)
target_link_libraries(bench_particles PRIVATE r3d benchmark::benchmark r3d_options r3d_native)
