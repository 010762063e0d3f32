cmake_minimum_required(VERSION 3.22)
project(shakebox VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHAKEBOX_WERROR "Treat compiler warnings as errors (CI switches this on)" OFF)
option(SHAKEBOX_SANITIZE "Build every target with -fsanitize=address,undefined" OFF)
option(SHAKEBOX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SHAKEBOX_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(SHAKEBOX_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz)" OFF)
option(SHAKEBOX_BUILD_PYTHON "Build the Python module (python/, pybind11) and its pytest suite" ON)
# A module built with ASan cannot be loaded by an interpreter built without
# it (the ASan runtime must come first in the process): under the sanitizers
# the Python module and its tests are left out, and the configure step says so.
if(SHAKEBOX_BUILD_PYTHON AND (SHAKEBOX_SANITIZE OR SHAKEBOX_BUILD_FUZZ))
  message(NOTICE "shakebox: the Python module (python/) and its pytest suite are SKIPPED in this "
                 "sanitizer build: an ASan module cannot be imported by Debian's unsanitized "
                 "/usr/bin/python3. The plain build runs them.")
  set(SHAKEBOX_BUILD_PYTHON OFF)
endif()
if(SHAKEBOX_BUILD_PYTHON)
  # The static libraries are linked into the module too. Without semantic
  # interposition GCC inlines and calls within a library as it does without -fPIC.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

# Warnings are set per target through this function, never globally, so that
# third-party headers pulled in as SYSTEM stay quiet.
function(shakebox_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(SHAKEBOX_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Fused multiply-add contraction would make results depend on the CPU flags the
# compiler chose; keep arithmetic exactly as written (Box2D does the same).
add_compile_options(-ffp-contract=off)
if(SHAKEBOX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SHAKEBOX_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHAKEBOX_BUILD_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is "
                        "clang's; got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Every library the targets link is instrumented for coverage and checked by
  # ASan and UBSan; the targets add libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Freetype REQUIRED)
# Debian's libeigen3-dev: the 2x2 tensors of the coarse-grained fields (analysis/).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Movies (render/video.h): FFmpeg's libraries encode and decode, libimagequant
# makes the GIF palette.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
pkg_check_modules(IMAGEQUANT REQUIRED IMPORTED_TARGET imagequant)
# Scale-out over MPI (pool/): built in where an MPI is found (Debian's
# libopenmpi-dev, installed by scripts/setup); -DSHAKEBOX_MPI=OFF builds
# without it, and the binary then always runs on one machine.
find_package(MPI QUIET COMPONENTS C)
option(SHAKEBOX_MPI "Build the MPI job pool in (pool/; default: on where MPI is found)" ${MPI_C_FOUND})
if(SHAKEBOX_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "shakebox: SHAKEBOX_MPI is ON but no MPI was found: install Open MPI "
                      "(apt-get install libopenmpi-dev openmpi-bin) or configure with -DSHAKEBOX_MPI=OFF")
endif()
message(STATUS "shakebox: MPI job pool ${SHAKEBOX_MPI}")

# The git version is baked into trajectories (/h5md/creator) and reports;
# it is read again at every build, not only when CMake configures.
set(SHAKEBOX_BUILD_FLAGS "${CMAKE_BUILD_TYPE} ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} sanitize=${SHAKEBOX_SANITIZE}")
set(SHAKEBOX_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/shakebox/version.h)
set(SHAKEBOX_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SHAKEBOX_VERSION_HEADER}
    -DPROJECT_VERSION=${PROJECT_VERSION} "-DSHAKEBOX_BUILD_FLAGS=${SHAKEBOX_BUILD_FLAGS}")
execute_process(COMMAND ${CMAKE_COMMAND} ${SHAKEBOX_VERSION_ARGS} -P
                ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake)
add_custom_target(shakebox_git_version
                  COMMAND ${CMAKE_COMMAND} ${SHAKEBOX_VERSION_ARGS} -P
                          ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
                  BYPRODUCTS ${SHAKEBOX_VERSION_HEADER}
                  COMMENT "shakebox: git version" VERBATIM)
add_library(shakebox_version INTERFACE)
target_include_directories(shakebox_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_library(shakebox::version ALIAS shakebox_version)
add_dependencies(shakebox_version shakebox_git_version)

add_subdirectory(files)
add_subdirectory(traj)
add_subdirectory(core)
add_subdirectory(lammps)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(study)
add_subdirectory(figures)
add_subdirectory(pool)
add_subdirectory(app)
if(SHAKEBOX_BUILD_PYTHON)
  if(SHAKEBOX_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(python)
endif()

if(SHAKEBOX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHAKEBOX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SHAKEBOX_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
