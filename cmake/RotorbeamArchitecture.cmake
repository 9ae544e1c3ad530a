# Which instruction set the whole project is compiled for: ROTORBEAM_ARCH.
#
#   auto (default)  -march=x86-64-v3 (AVX2 + FMA) when the compiler accepts it and the build
#                   machine runs it, else the compiler's baseline (x86-64: SSE2)
#   baseline        no -march flag: a binary that runs on any x86-64
#   <value>         -march=<value>, e.g. native or x86-64-v2
#
# Why: Eigen's dense kernels are compiled, not dispatched at run time. With SSE2 only, the
# 42×42 products and the Lyapunov certificate of an SDRE update run at half the speed
# (FD N = 21 closed loop: 1.13 s per simulated second with SSE2, 0.89 s with x86-64-v3;
# docs/performance.md). The flag is a PUBLIC compile option of rotorbeam_riccati, so it
# reaches every target that links rotorbeam, the installed package's users included: all
# code that shares Eigen objects must agree on the instruction set, or Eigen's alignment
# assumptions differ between objects and it crashes (docs/performance.md).

set(ROTORBEAM_ARCH "auto" CACHE STRING "Instruction set: auto | baseline | a -march value")

function(rotorbeam_resolve_arch out)
  if(ROTORBEAM_ARCH STREQUAL "baseline" OR ROTORBEAM_ARCH STREQUAL "")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  if(NOT ROTORBEAM_ARCH STREQUAL "auto")
    set(${out} "-march=${ROTORBEAM_ARCH}" PARENT_SCOPE)
    return()
  endif()
  if(CMAKE_CROSSCOMPILING OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  # Compiled with the flag and run here: a machine without AVX2/FMA fails the run (or the
  # CPU check), and the build stays at the baseline.
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_runs([=[
    int main() {
      __builtin_cpu_init();
      const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                      __builtin_cpu_supports("bmi2");
      volatile double a = 1.5, b = 2.0, c = 0.25;
      return v3 && a * b + c == 3.25 ? 0 : 1;
    }]=] ROTORBEAM_HOST_RUNS_X86_64_V3)
  if(ROTORBEAM_HOST_RUNS_X86_64_V3)
    set(${out} "-march=x86-64-v3" PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

rotorbeam_resolve_arch(ROTORBEAM_ARCH_FLAG)
if(ROTORBEAM_ARCH_FLAG)
  message(STATUS "rotorbeam: compiling for ${ROTORBEAM_ARCH_FLAG} (ROTORBEAM_ARCH=${ROTORBEAM_ARCH})")
else()
  message(STATUS "rotorbeam: compiling for the compiler's baseline instruction set (ROTORBEAM_ARCH=${ROTORBEAM_ARCH})")
endif()
