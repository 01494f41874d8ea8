# bench/ — Google Benchmark suites. `skyisle bench ...` subcommands print the
# user-facing figures; these give per-component medians (--benchmark_repetitions).
set(BENCH_SOURCES
  bench_sim.cpp
  bench_rl.cpp
)
if(BENCH_SOURCES)
  add_executable(skyisle_bench ${BENCH_SOURCES})
  target_compile_options(skyisle_bench PRIVATE ${SKYISLE_WARNINGS})
  target_link_libraries(skyisle_bench PRIVATE skyisle_sim benchmark::benchmark_main)
  target_link_libraries(skyisle_bench PRIVATE skyisle_rl)  # bench_rl.cpp
endif()
