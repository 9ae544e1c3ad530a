find_package(GTest REQUIRED)
include(GoogleTest)

# The tests find their data under ROTORBEAM_SOURCE_DIR (the CAREX problems in
# tests/data/carex) and the built command-line tool at ROTORBEAM_CLI (end-to-end tests).

# Tests of the Riccati solver link only it and its JSON reader: it stands alone.
set(RICCATI_TESTS riccati_test carex_test care_problem_test riccati_hard_test
  riccati_differential_test)

# Each tier's per-test time-out [s] in Release: a unit test that needs a minute has become
# something else. The sanitizers run the code several times slower: there they are scaled.
if(ROTORBEAM_SANITIZE)
  set(timeout_scale 5)
else()
  set(timeout_scale 1)
endif()
math(EXPR ROTORBEAM_TIMEOUT_unit "120 * ${timeout_scale}")
math(EXPR ROTORBEAM_TIMEOUT_integration "300 * ${timeout_scale}")
math(EXPR ROTORBEAM_TIMEOUT_slow "1500 * ${timeout_scale}")

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name IN_LIST RICCATI_TESTS)
    target_link_libraries(${name} PRIVATE rotorbeam::care rotorbeam::care_json GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE rotorbeam::rotorbeam GTest::gtest_main)
    if(name STREQUAL "beam_eigenvalues_test" OR name STREQUAL "error_controlled_integrators_test"
       OR name STREQUAL "structured_newton_solver_test")
      target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)  # a private helper
    endif()
    if(name MATCHES "^cli_")
      add_dependencies(${name} rotorbeam_cli)  # end-to-end tests run the built tool
    endif()
  endif()
  target_compile_definitions(${name} PRIVATE
    ROTORBEAM_CLI="$<TARGET_FILE:rotorbeam_cli>"
    ROTORBEAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ROTORBEAM_PROJECT_VERSION="${PROJECT_VERSION}")
  # Tiers (docs/testing.md): the end-to-end tests of the built tool (cli_*) are `integration`,
  # the others `unit`; a suite whose name ends in Slow is `slow` (scripts/test.sh --all).
  if(name MATCHES "^cli_")
    set(tier integration)
  else()
    set(tier unit)
  endif()
  gtest_discover_tests(${name} TEST_FILTER "-*Slow.*:*Slow/*" TEST_LIST ${name}_fast
    DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${tier} TIMEOUT ${ROTORBEAM_TIMEOUT_${tier}})
  gtest_discover_tests(${name} TEST_FILTER "*Slow.*:*Slow/*" TEST_LIST ${name}_slow
    DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT ${ROTORBEAM_TIMEOUT_slow})
endforeach()

# The module rules (scripts/check_layout.sh): no I/O in physics headers, short files, no
# references outside the repository, every module named in the README.
add_test(NAME Layout.ModuleRules COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_layout.sh)
set_tests_properties(Layout.ModuleRules PROPERTIES LABELS unit)
# Every test has exactly one tier (scripts/check_test_tiers.sh).
add_test(NAME Layout.TestTiers COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_test_tiers.sh)
set_tests_properties(Layout.TestTiers PROPERTIES LABELS unit ENVIRONMENT "BUILD_DIR=${CMAKE_BINARY_DIR}")

# The Dask driver of sweeps (python/rotorbeam/sweep.py) on a LocalCluster: pytest under Debian's
# python (python3-distributed); skipped (not passed) where distributed is missing.
find_program(ROTORBEAM_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ROTORBEAM_SYSTEM_PYTHON)
  add_test(NAME Python.DaskSweep
    COMMAND ${ROTORBEAM_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/python/test_dask_sweep.py)
  set_tests_properties(Python.DaskSweep PROPERTIES
    # build/python: the package with its extension, for the cases run in the workers' processes
    # (without it the driver is loaded by its file and those tests are skipped).
    ENVIRONMENT "ROTORBEAM_CLI=$<TARGET_FILE:rotorbeam_cli>;PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    LABELS slow TIMEOUT 600 SKIP_REGULAR_EXPRESSION "[0-9]+ skipped")
endif()
