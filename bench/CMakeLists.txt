find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)

# phase and its peers (Boost.Odeint) side by side in one binary, so ratios are read in one run.
add_executable(phase_bench_string string_bench.cpp)
target_link_libraries(phase_bench_string PRIVATE phase::phase benchmark::benchmark Boost::headers)
