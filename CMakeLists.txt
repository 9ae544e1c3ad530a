cmake_minimum_required(VERSION 3.20)
project(rotorbeam VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROTORBEAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROTORBEAM_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(ROTORBEAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTORBEAM_FUZZ "Build the libFuzzer target (needs clang)" OFF)
# The Python extension (python/) links the static module libraries into a shared object, so
# every library is position-independent code (-DCMAKE_POSITION_INDEPENDENT_CODE=OFF to measure
# without; the extension then fails to link).
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/RotorbeamArchitecture.cmake)  # ROTORBEAM_ARCH

if(ROTORBEAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(LAPACK REQUIRED)
find_package(Threads REQUIRED)
find_library(LAPACKE_LIBRARY NAMES lapacke REQUIRED)

find_package(fmt REQUIRED)
# The adaptive (ARKODE ERKStep) and implicit (CVODE BDF, dense LU) time integrators.
set(ROTORBEAM_SUNDIALS_COMPONENTS arkode cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(SUNDIALS 6 REQUIRED COMPONENTS ${ROTORBEAM_SUNDIALS_COMPONENTS})

# --- Modules: one static library per folder of src/ and include/rotorbeam/ -----------------
# Dependencies point one way: study → config, io → simulation, analysis → control → model → aero,
# care.
# Every module sees the public headers (include/) and the private helpers of src/common/
# (number formatting, range checks), which use {fmt}.
function(rotorbeam_module name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/*.cpp)
  add_library(rotorbeam_${name} STATIC ${sources})
  add_library(rotorbeam::${name} ALIAS rotorbeam_${name})
  set_target_properties(rotorbeam_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(rotorbeam_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(rotorbeam_${name} PRIVATE -Wall -Wextra -Wpedantic)
  if(ROTORBEAM_ARCH_FLAG)
    # PUBLIC: everything that links the library shares Eigen objects with it (see the file).
    target_compile_options(rotorbeam_${name} PUBLIC ${ROTORBEAM_ARCH_FLAG})
  endif()
  set(ROTORBEAM_MODULES ${ROTORBEAM_MODULES} rotorbeam_${name} PARENT_SCOPE)
endfunction()

# care: the Riccati solver. Eigen in its interface; LAPACK and SLICOT (SB02MD, SB02OD,
# MB04DD, SB03MY; Fortran, called through the gfortran ABI) behind it. No JSON, no model.
rotorbeam_module(care care)
find_library(SLICOT_LIBRARY slicot REQUIRED)
target_link_libraries(rotorbeam_care PUBLIC Eigen3::Eigen PRIVATE ${SLICOT_LIBRARY} ${LAPACKE_LIBRARY} LAPACK::LAPACK)

# aero: the rotor's air loads: polars, the flat plate, blade elements with no, uniform
# (momentum) or BEMT inflow, their root finding and vectorized paths. Eigen only; reads and
# writes no files. The beam (model) sees it through rotorbeam/aero/aerodynamic_model.hpp and
# builds it through aerodynamics_factory.hpp (scripts/check_layout.sh).
rotorbeam_module(aero aero)
target_link_libraries(rotorbeam_aero PUBLIC Eigen3::Eigen PRIVATE fmt::fmt m)
# The loops over the load grid's stations call libmvec's vector elementary functions
# (src/aero/vector_math.hpp): OpenMP's simd directives without its runtime, and no errno.
set_source_files_properties(src/aero/blade_element_grid.cpp src/aero/bemt_batch.cpp
  PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno;-fno-trapping-math")

# model: parameters, quadrature, mode shapes, the Dynamics interface, the hub–beam equations
# and both discretizations. Eigen, and LAPACK's dgeev for the beam's eigenvalues
# (src/model/beam_eigenvalues.hpp); reads and writes no files.
rotorbeam_module(model model)
target_link_libraries(rotorbeam_model PUBLIC rotorbeam_aero Eigen3::Eigen PRIVATE fmt::fmt m ${LAPACKE_LIBRARY} LAPACK::LAPACK)

# control: the controller interface, SDRE options and controller, the factory.
rotorbeam_module(control control)
target_link_libraries(rotorbeam_control PUBLIC rotorbeam_model rotorbeam_care PRIVATE fmt::fmt)

# simulation: integrators, the time loop, response metrics. SUNDIALS stays behind
# src/simulation/ (no SUNDIALS type in a public header).
rotorbeam_module(simulation simulation)
target_link_libraries(rotorbeam_simulation PUBLIC rotorbeam_control rotorbeam_model PRIVATE fmt::fmt
  SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  ${LAPACKE_LIBRARY} LAPACK::LAPACK)

# analysis: the linear analyses of the rotor: frequencies at speed, Campbell diagram,
# linearization about trim with the SDRE gain.
rotorbeam_module(analysis analysis)
target_link_libraries(rotorbeam_analysis PUBLIC rotorbeam_control rotorbeam_model PRIVATE fmt::fmt)

# io: every file format. care_json (CAREX-format Riccati problems and results) is a target of
# its own so that the Riccati solver's users and tests need nothing of the rotor model.
add_library(rotorbeam_care_json STATIC src/io/care_json.cpp)
add_library(rotorbeam::care_json ALIAS rotorbeam_care_json)
set_target_properties(rotorbeam_care_json PROPERTIES EXPORT_NAME care_json)
target_include_directories(rotorbeam_care_json PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rotorbeam_care_json PUBLIC rotorbeam_care nlohmann_json::nlohmann_json)
target_compile_options(rotorbeam_care_json PRIVATE -Wall -Wextra -Wpedantic)
list(APPEND ROTORBEAM_MODULES rotorbeam_care_json)
rotorbeam_module(io io)
get_target_property(io_sources rotorbeam_io SOURCES)
list(REMOVE_ITEM io_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/io/care_json.cpp)
set_property(TARGET rotorbeam_io PROPERTY SOURCES ${io_sources})
target_link_libraries(rotorbeam_io PUBLIC rotorbeam_care_json rotorbeam_simulation rotorbeam_analysis rotorbeam_control
  nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

# config: TOML and --set, the only place where strings become options.
rotorbeam_module(config config)
target_link_libraries(rotorbeam_config PUBLIC rotorbeam_simulation rotorbeam_control rotorbeam_model
  nlohmann_json::nlohmann_json PRIVATE rotorbeam_io tomlplusplus::tomlplusplus fmt::fmt)

# study: one configured run from start to files, and the paper's study.
rotorbeam_module(study study)
target_link_libraries(rotorbeam_study PUBLIC rotorbeam_config rotorbeam_io rotorbeam_simulation
  PRIVATE Threads::Threads fmt::fmt)
# The build's description (version, commit, compiler, LAPACK/SLICOT) for --version and
# summary.json: regenerated at every build, rewritten only when it changes.
string(REPLACE ";" " " ROTORBEAM_LAPACK_TEXT "${LAPACK_LIBRARIES}")
set(ROTORBEAM_BUILD_INFO_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info_values.hpp)
add_custom_target(rotorbeam_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${ROTORBEAM_BUILD_INFO_HEADER}
    -DVERSION=${PROJECT_VERSION} "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DLAPACK=${ROTORBEAM_LAPACK_TEXT}" -DSLICOT=${SLICOT_LIBRARY}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/RotorbeamBuildInfo.cmake
  BYPRODUCTS ${ROTORBEAM_BUILD_INFO_HEADER}
  COMMENT "rotorbeam build info")
add_dependencies(rotorbeam_study rotorbeam_build_info)
target_include_directories(rotorbeam_study PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rotorbeam_study PRIVATE ${CMAKE_DL_LIBS})

# rotorbeam::rotorbeam: everything.
add_library(rotorbeam INTERFACE)
add_library(rotorbeam::rotorbeam ALIAS rotorbeam)
target_link_libraries(rotorbeam INTERFACE rotorbeam_study)

# --- The command-line tool: a thin driver over the library -----------------------------------
file(GLOB ROTORBEAM_APP_SOURCES CONFIGURE_DEPENDS apps/rotorbeam/*.cpp)
add_executable(rotorbeam_cli ${ROTORBEAM_APP_SOURCES})
set_target_properties(rotorbeam_cli PROPERTIES OUTPUT_NAME rotorbeam)
target_link_libraries(rotorbeam_cli PRIVATE rotorbeam CLI11::CLI11 fmt::fmt Threads::Threads)
target_compile_definitions(rotorbeam_cli PRIVATE ROTORBEAM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Its figures and reports are the Python package's (python/CMakeLists.txt installs the pure-Python
# package to share/rotorbeam/python for it).
target_compile_options(rotorbeam_cli PRIVATE -Wall -Wextra -Wpedantic)

if(ROTORBEAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROTORBEAM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
# --- Python: `import rotorbeam` (python/CMakeLists.txt; ROTORBEAM_BUILD_PYTHON) --------------
add_subdirectory(python)
if(ROTORBEAM_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# --- Package export: find_package(rotorbeam) gives rotorbeam::rotorbeam ----------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS rotorbeam ${ROTORBEAM_MODULES} EXPORT rotorbeamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rotorbeam_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/rotorbeam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rotorbeamTargets NAMESPACE rotorbeam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotorbeam)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rotorbeamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
# The static targets need their private dependencies at link time, so the package finds them
# all; SLICOT and LAPACKE are linked by the paths found here.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/rotorbeamConfig.cmake
  "include(CMakeFindDependencyMacro)\n"
  "find_dependency(Eigen3 3.4 NO_MODULE)\nfind_dependency(nlohmann_json 3.10)\n"
  "find_dependency(tomlplusplus)\nfind_dependency(fmt)\nfind_dependency(Threads)\n"
  "find_dependency(LAPACK)\nfind_dependency(SUNDIALS 6 COMPONENTS ${ROTORBEAM_SUNDIALS_COMPONENTS})\n"
  "include(\${CMAKE_CURRENT_LIST_DIR}/rotorbeamTargets.cmake)\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rotorbeamConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rotorbeamConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotorbeam)
