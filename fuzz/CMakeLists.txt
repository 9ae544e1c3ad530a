# The libFuzzer target of the configuration parser (added by the top level when
# ROTORBEAM_FUZZ=ON). It needs clang (libFuzzer ships with clang's runtime, Debian package
# libclang-rt-14-dev). scripts/fuzz.sh configures, builds and runs it.
#
# The model sources are compiled again here, instrumented for coverage and with ASan and
# UBSan, and with toml++ header-only so that the TOML parser itself is instrumented too
# (the library build links Debian's precompiled libtomlplusplus.so).

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROTORBEAM_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++, or use scripts/fuzz.sh")
endif()

set(ROTORBEAM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -gline-tables-only)

set(rotorbeam_model_sources)
foreach(module rotorbeam_aero rotorbeam_model rotorbeam_control rotorbeam_simulation rotorbeam_config)
  get_target_property(module_sources ${module} SOURCES)
  list(APPEND rotorbeam_model_sources ${module_sources})
endforeach()
# The configuration reads a table polar's file (aerodynamics.polar_file), a blade table
# (blade.properties) and a prescribed hub's speed table (hub.speed_file) through io/.
list(APPEND rotorbeam_model_sources ${PROJECT_SOURCE_DIR}/src/io/polar_csv.cpp
  ${PROJECT_SOURCE_DIR}/src/io/section_properties_csv.cpp
  ${PROJECT_SOURCE_DIR}/src/io/speed_table_csv.cpp)
add_library(rotorbeam_fuzz_model STATIC ${rotorbeam_model_sources})
target_include_directories(rotorbeam_fuzz_model PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
get_target_property(toml_include_dirs tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(rotorbeam_fuzz_model PRIVATE ${toml_include_dirs})
target_compile_definitions(rotorbeam_fuzz_model PRIVATE TOML_HEADER_ONLY=1)
target_compile_options(rotorbeam_fuzz_model PRIVATE ${ROTORBEAM_FUZZ_FLAGS})
# The time loop's error-controlled integrators (src/simulation/) call SUNDIALS.
target_link_libraries(rotorbeam_fuzz_model PUBLIC rotorbeam_care Eigen3::Eigen
  nlohmann_json::nlohmann_json fmt::fmt Threads::Threads SUNDIALS::arkode_shared
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared)

add_executable(config_fuzzer config_fuzzer.cpp)
target_compile_options(config_fuzzer PRIVATE ${ROTORBEAM_FUZZ_FLAGS})
target_link_options(config_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(config_fuzzer PRIVATE rotorbeam_fuzz_model)

# The polar CSV parser's fuzzer (polar_csv_fuzzer.cpp): only the polar sources, instrumented.
add_executable(polar_csv_fuzzer polar_csv_fuzzer.cpp ${PROJECT_SOURCE_DIR}/src/aero/polar.cpp
  ${PROJECT_SOURCE_DIR}/src/io/polar_csv.cpp)
target_include_directories(polar_csv_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/src)
target_compile_options(polar_csv_fuzzer PRIVATE ${ROTORBEAM_FUZZ_FLAGS})
target_link_options(polar_csv_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
# polar.cpp's messages format numbers with {fmt} (src/common/format.hpp).
target_link_libraries(polar_csv_fuzzer PRIVATE fmt::fmt)

# The blade property table's fuzzer (section_properties_csv_fuzzer.cpp): the CSV reader and
# SectionProperties, instrumented.
add_executable(section_properties_csv_fuzzer section_properties_csv_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/model/section_properties.cpp
  ${PROJECT_SOURCE_DIR}/src/io/section_properties_csv.cpp)
target_include_directories(section_properties_csv_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/src)
target_compile_options(section_properties_csv_fuzzer PRIVATE ${ROTORBEAM_FUZZ_FLAGS})
target_link_options(section_properties_csv_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(section_properties_csv_fuzzer PRIVATE fmt::fmt)

# The sweep specification's fuzzer (sweep_spec_fuzzer.cpp): the spec parser and the expansion
# of small sweeps, on the same instrumented configuration sources.
add_executable(sweep_spec_fuzzer sweep_spec_fuzzer.cpp)
target_compile_options(sweep_spec_fuzzer PRIVATE ${ROTORBEAM_FUZZ_FLAGS})
target_compile_definitions(sweep_spec_fuzzer PRIVATE
  ROTORBEAM_SWEEP_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus_sweep")
target_link_options(sweep_spec_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(sweep_spec_fuzzer PRIVATE rotorbeam_fuzz_model)

# The prescribed hub's speed table (speed_table_fuzzer.cpp): its reader and the profile.
add_executable(speed_table_fuzzer speed_table_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/io/speed_table_csv.cpp ${PROJECT_SOURCE_DIR}/src/model/spin_profile.cpp)
target_include_directories(speed_table_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/src)
target_compile_options(speed_table_fuzzer PRIVATE ${ROTORBEAM_FUZZ_FLAGS})
target_link_options(speed_table_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(speed_table_fuzzer PRIVATE fmt::fmt)
