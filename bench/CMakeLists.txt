# Google Benchmark programs, one hot path each. Run in Release: make bench.
# The first one precompiles the headers they all include; the rest reuse them.
function(hpn_benchmark unit)
  add_executable(${unit}_benchmark ${unit}_benchmark.cc)
  target_link_libraries(${unit}_benchmark PRIVATE hpn::hpn benchmark::benchmark
    benchmark::benchmark_main hpn_compile_options)
  if(unit STREQUAL "arm7_world")
    hpn_precompile_headers(${unit}_benchmark <benchmark/benchmark.h>)
  else()
    hpn_reuse_precompiled_headers(${unit}_benchmark arm7_world_benchmark)
  endif()
endfunction()

hpn_benchmark(arm7_world)
hpn_benchmark(dataset_io)
hpn_benchmark(flow)
hpn_benchmark(mlp)
hpn_benchmark(optimal_transport)
hpn_benchmark(pixel_model)
target_link_libraries(pixel_model_benchmark PRIVATE TBB::tbb)
hpn_benchmark(reverse_scoring)
hpn_benchmark(stack_world)
target_link_libraries(reverse_scoring_benchmark PRIVATE TBB::tbb)
hpn_benchmark(training)
