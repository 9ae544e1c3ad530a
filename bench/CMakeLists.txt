# Google Benchmark suite (docs/performance.md; run everything with scripts/bench.sh).
find_package(benchmark 1.7 REQUIRED)

add_executable(dynamics_benchmark dynamics_benchmark.cpp)
target_link_libraries(dynamics_benchmark PRIVATE rotorbeam benchmark::benchmark)
target_compile_options(dynamics_benchmark PRIVATE -Wall -Wextra -Wpedantic)

# Riccati solves on exported SDRE matrices and the SDRE closed loop (docs/performance.md,
# "Riccati and SDRE"); also the timing mode of scripts/compare_riccati.sh.
add_executable(riccati_benchmark riccati_benchmark.cpp)
target_link_libraries(riccati_benchmark PRIVATE rotorbeam benchmark::benchmark LAPACK::LAPACK)
target_compile_definitions(riccati_benchmark PRIVATE ROTORBEAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(riccati_benchmark PRIVATE -Wall -Wextra -Wpedantic)

# Direct solves of the CAREX benchmark problems in tests/data/carex (their correctness checks
# are tests/carex_test.cpp).
add_executable(carex_benchmark carex_benchmark.cpp)
target_link_libraries(carex_benchmark PRIVATE rotorbeam::care rotorbeam::care_json benchmark::benchmark)
target_compile_definitions(carex_benchmark PRIVATE ROTORBEAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(carex_benchmark PRIVATE -Wall -Wextra -Wpedantic)

# The linear analyses: frequencies at speed, Campbell diagram, linearization
# (docs/performance.md, "Linear analyses").
add_executable(analysis_benchmark analysis_benchmark.cpp)
target_link_libraries(analysis_benchmark PRIVATE rotorbeam benchmark::benchmark)
target_compile_options(analysis_benchmark PRIVATE -Wall -Wextra -Wpedantic)

# What the progress display costs the time loop: the same simulation with and without it,
# alternating in one run (bench/progress_benchmark.cpp).
add_executable(progress_benchmark progress_benchmark.cpp)
target_link_libraries(progress_benchmark PRIVATE rotorbeam benchmark::benchmark)
target_compile_options(progress_benchmark PRIVATE -Wall -Wextra -Wpedantic)
# Throughput of a local sweep with 1 and 2 jobs against run_case alone (docs/performance.md,
# "Sweeps").
add_executable(sweep_benchmark sweep_benchmark.cpp)
target_link_libraries(sweep_benchmark PRIVATE rotorbeam benchmark::benchmark)
target_compile_options(sweep_benchmark PRIVATE -Wall -Wextra -Wpedantic)
# x → ẋ with each air model: flat plate against blade elements with no, uniform and BEMT
# inflow (docs/performance.md, "Rotor aerodynamics").
add_executable(aerodynamics_benchmark aerodynamics_benchmark.cpp)
target_link_libraries(aerodynamics_benchmark PRIVATE rotorbeam benchmark::benchmark)
target_compile_options(aerodynamics_benchmark PRIVATE -Wall -Wextra -Wpedantic)
# X(0) of the Riccati differential equation against the CARE solves of the same SDRE matrices
# (bench/riccati_differential_benchmark.cpp; docs/performance.md, "Riccati differential
# equation").
add_executable(riccati_differential_benchmark riccati_differential_benchmark.cpp)
target_link_libraries(riccati_differential_benchmark PRIVATE rotorbeam::care rotorbeam::care_json benchmark::benchmark)
target_compile_definitions(riccati_differential_benchmark PRIVATE ROTORBEAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(riccati_differential_benchmark PRIVATE -Wall -Wextra -Wpedantic)
# The control update of each controller mode (SDRE, finite horizon, scheduled LQR) along the
# FD N = 21 closed loop, and its real-time factor (bench/controller_modes_benchmark.cpp;
# docs/performance.md, "Controller modes").
add_executable(controller_modes_benchmark controller_modes_benchmark.cpp)
target_link_libraries(controller_modes_benchmark PRIVATE rotorbeam benchmark::benchmark)
target_compile_definitions(controller_modes_benchmark PRIVATE ROTORBEAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(controller_modes_benchmark PRIVATE -Wall -Wextra -Wpedantic)
