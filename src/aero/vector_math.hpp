#pragma once
// The vector variants of the C library's elementary functions, for loops over the load-grid
// stations (blade_element_grid.cpp, bemt_batch.cpp). glibc's libmvec (part of the C library
// since 2.22; atan, asin and expm1 since 2.35) implements each for 2, 4 and 8 doubles to
// within 4 ulp; declared "simd", a call in a `#pragma omp simd` loop becomes a call of the
// variant the target has (SSE2, AVX2, AVX-512). glibc's <math.h> declares them so only under
// -ffast-math, which this project does not use; the translation units that include this file
// are compiled with -fopenmp-simd and -fno-math-errno instead (CMakeLists.txt), which make
// the declarations effective and the functions free of side effects.
//
// GCC vectorizes such a loop only without control flow around the calls: the loops call the
// functions on arrays and select afterwards, in loops of their own.

extern "C" {
#pragma omp declare simd notinbranch
double sin(double) noexcept;
#pragma omp declare simd notinbranch
double cos(double) noexcept;
#pragma omp declare simd notinbranch
double atan(double) noexcept;
#pragma omp declare simd notinbranch
double asin(double) noexcept;
#pragma omp declare simd notinbranch
double expm1(double) noexcept;
}
