# Google Benchmark programs, one hot path each. Run in Release: make bench.
function(hpn_benchmark unit)
  add_executable(${unit}_benchmark ${unit}_benchmark.cc)
  target_link_libraries(${unit}_benchmark PRIVATE hpn::hpn benchmark::benchmark
    benchmark::benchmark_main hpn_compile_options)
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
