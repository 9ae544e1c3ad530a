# Python bindings: the compiled extension rotorbeam._rotorbeam (pybind11, python/src/) and the
# pure-Python package around it (python/rotorbeam/). The build tree holds an importable copy of
# the package, build/python/rotorbeam/ (the .py files are symbolic links to the sources, so
# edits need no rebuild): PYTHONPATH=build/python /usr/bin/python3 -c "import rotorbeam".
# `cmake --install BUILD --component python` puts the package into the interpreter's
# dist-packages under CMAKE_INSTALL_PREFIX (README, "Python").

# The pure-Python package (python/rotorbeam/, with its subpackages plot/ and report/), linked
# into the build tree's package whether or not the extension is built: the CLI draws its figures
# and writes its reports with `python3 -m rotorbeam.plot` / `-m rotorbeam.report`, which need
# NumPy and matplotlib only (apps/rotorbeam/support.cpp finds build/python/ beside the tool).
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/rotorbeam)
file(GLOB_RECURSE package_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam
  ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam/*.py ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam/py.typed)
list(FILTER package_sources EXCLUDE REGEX "__pycache__")
file(GLOB_RECURSE linked_sources LIST_DIRECTORIES false ${package_dir}/*.py)
foreach(link ${linked_sources})  # links to moved or deleted files (plot.py became plot/)
  if(IS_SYMLINK ${link} AND NOT EXISTS ${link})
    file(REMOVE ${link})
  endif()
endforeach()
foreach(file ${package_sources})
  get_filename_component(folder ${package_dir}/${file} DIRECTORY)
  file(MAKE_DIRECTORY ${folder})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam/${file} ${package_dir}/${file} SYMBOLIC)
endforeach()
# Beside the installed tool (<prefix>/bin/rotorbeam finds <prefix>/share/rotorbeam/python/):
# the figures and reports of an installed CLI, with or without the extension.
foreach(file ${package_sources})
  get_filename_component(folder ${file} DIRECTORY)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam/${file}
    DESTINATION ${CMAKE_INSTALL_DATADIR}/rotorbeam/python/rotorbeam/${folder})
endforeach()

# Debian's interpreter (with python3-numpy, -scipy, -matplotlib) unless told otherwise: the
# first python3 on PATH may be another build without those packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings")
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
set(rotorbeam_python_default OFF)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  # Not under the sanitizers or the fuzzer: an instrumented extension needs the sanitizer
  # runtime preloaded into the interpreter.
  if(pybind11_FOUND AND NOT ROTORBEAM_SANITIZE AND NOT ROTORBEAM_FUZZ)
    set(rotorbeam_python_default ON)
  endif()
endif()
option(ROTORBEAM_BUILD_PYTHON "Build the Python extension (needs pybind11-dev, python3-dev)" ${rotorbeam_python_default})
if(NOT ROTORBEAM_BUILD_PYTHON)
  message(STATUS "rotorbeam: Python bindings off (pybind11 found: ${pybind11_FOUND}; ROTORBEAM_BUILD_PYTHON)")
  return()
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "ROTORBEAM_BUILD_PYTHON needs Python (found: ${Python_FOUND}) and pybind11 (found: "
                      "${pybind11_FOUND}); install python3-dev pybind11-dev")
endif()
message(STATUS "rotorbeam: Python bindings for ${Python_EXECUTABLE} (${Python_VERSION})")

file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO and no stripping (the numerics are in the static libraries anyway).
pybind11_add_module(_rotorbeam MODULE NO_EXTRAS ${binding_sources})
target_link_libraries(_rotorbeam PRIVATE rotorbeam::rotorbeam fmt::fmt)
target_include_directories(_rotorbeam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(_rotorbeam PRIVATE ROTORBEAM_VERSION="${PROJECT_VERSION}")
target_compile_options(_rotorbeam PRIVATE -Wall -Wextra)
set_target_properties(_rotorbeam PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})


# Installed beside the interpreter's other packages: <prefix>/lib/python3.X/dist-packages on
# Debian (on its sys.path for /usr/local), site-packages elsewhere.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE interpreter_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
if(interpreter_platlib MATCHES "dist-packages$")
  set(packages_folder dist-packages)
else()
  set(packages_folder site-packages)
endif()
set(ROTORBEAM_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${packages_folder}"
  CACHE STRING "Where the Python package is installed, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS _rotorbeam LIBRARY DESTINATION ${ROTORBEAM_PYTHON_INSTALL_DIR}/rotorbeam COMPONENT python)
foreach(file ${package_sources})
  get_filename_component(folder ${file} DIRECTORY)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/rotorbeam/${file}
    DESTINATION ${ROTORBEAM_PYTHON_INSTALL_DIR}/rotorbeam/${folder} COMPONENT python)
endforeach()
