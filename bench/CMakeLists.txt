find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)

# phase and its peers (Boost.Odeint) side by side in one binary, so ratios are read in one run.
add_executable(phase_bench_string string_bench.cpp)
target_link_libraries(phase_bench_string PRIVATE phase::phase benchmark::benchmark Boost::headers)

find_package(fmt REQUIRED)
# Work–precision of the adaptive methods against Boost.Odeint's, on the reference problems.
add_executable(phase_bench_work_precision work_precision_bench.cpp)
target_link_libraries(phase_bench_work_precision PRIVATE phase::phase Boost::headers fmt::fmt
                                                         phase_options)
target_compile_definitions(phase_bench_work_precision PRIVATE
  PHASE_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")

# Cloth n x n on a sphere: cost per evaluation, rk4 at its largest stable step, baraff_witkin.
add_executable(phase_bench_cloth cloth_bench.cpp)
target_link_libraries(phase_bench_cloth PRIVATE phase::phase fmt::fmt phase_options)
