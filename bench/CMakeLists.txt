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
target_include_directories(phase_bench_work_precision PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(phase_bench_work_precision PRIVATE
  PHASE_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Cloth n x n on a sphere: cost per evaluation, rk4 at its largest stable step, baraff_witkin.
add_executable(phase_bench_cloth cloth_bench.cpp)
target_link_libraries(phase_bench_cloth PRIVATE phase::phase fmt::fmt phase_options)

# The cloth strain limit: stretch without and with it, and its cost per step (docs/cloth.md).
add_executable(phase_bench_strain_limit strain_limit_bench.cpp)
target_link_libraries(phase_bench_strain_limit PRIVATE phase::phase fmt::fmt phase_options)

# Stiff problems against SUNDIALS CVODE (linked here only, never into the library), and the
# Baraff-Witkin cloth step. Uses the test-local step loop and problems under tests/.
find_package(SUNDIALS REQUIRED CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/sundials)
# stiff_cvode.hpp, stiff_rows.hpp; phase_stiff_verdict judges issue 12's goal from the rows.
add_executable(phase_bench_stiff stiff_bench.cpp)
target_link_libraries(phase_bench_stiff PRIVATE phase::phase phase_options SUNDIALS::cvode_shared
                      SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
                      SUNDIALS::sunlinsoldense_shared)
target_include_directories(phase_bench_stiff PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(phase_bench_stiff PRIVATE
  PHASE_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(phase_stiff_verdict stiff_verdict.cpp)

# 1 against 2 threads on the cloth (baraff_witkin) and a large smoke plume (rk4).
add_executable(phase_bench_threads threads_bench.cpp)
target_link_libraries(phase_bench_threads PRIVATE phase::phase fmt::fmt phase_options)

# The 2-D Brusselator at N = 32 and 128: bdf with sparse LU and with matrix-free GMRES, radau5,
# rodas5p (docs/stiff.md, large sparse systems).
add_executable(phase_bench_brusselator brusselator_bench.cpp)
target_link_libraries(phase_bench_brusselator PRIVATE phase::phase phase_options
                      SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunlinsolspgmr_shared)
target_include_directories(phase_bench_brusselator PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(phase_bench_brusselator PRIVATE
  PHASE_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# The network's part of the scaling model (docs/scaling.md): message latency, bandwidth and an
# MPI_Allreduce between two ranks. Only where MPI is installed; run it under mpirun -np 2.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(phase_bench_mpi_pingpong mpi_pingpong_bench.cpp)
  target_link_libraries(phase_bench_mpi_pingpong PRIVATE MPI::MPI_CXX phase_options)
endif()

# The cloth on the ball under phase's baraff_witkin and under Bullet's soft-body cloth (Debian's
# libbullet-dev, linked here only) at 1, 4 and 10 substeps per frame (docs/cloth.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
add_executable(phase_bench_cloth_bullet cloth_bullet_bench.cpp)
target_link_libraries(phase_bench_cloth_bullet PRIVATE phase::phase fmt::fmt PkgConfig::BULLET phase_options)

# Cloth self-collision's cost on the cloth dropped on the ball, off against on.
add_executable(phase_bench_self_collision self_collision_bench.cpp)
target_link_libraries(phase_bench_self_collision PRIVATE phase::phase fmt::fmt phase_options)
