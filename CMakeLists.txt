cmake_minimum_required(VERSION 3.22)
project(coalesce VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(COALESCE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Warnings are errors in CI and tools/test (which turn this on), not for users
# building with another compiler version that warns about something new.
option(COALESCE_WERROR "Treat warnings as errors" OFF)
# The GoogleTest suites and the scenario tests; the libraries and the
# command need no GoogleTest.
option(BUILD_TESTING "Build the test suite (needs GoogleTest)" ON)

# Determinism is a build setting: no fused multiply-add contraction, so the same
# scenario and seed give the same trajectories bit for bit. PUBLIC on every
# library target too (coalesce_options), so a user's program built against the
# installed package computes what ours does.
add_compile_options(-Wall -Wextra)
# GCC 12 at -O3 (Release) reports overlapping memcpy in std::string's
# operator+(const char*, std::string&&) wherever a literal is prepended to a
# temporary string: a false positive of the compiler (GCC bug 105329, fixed
# in GCC 13), not of this code, met in a dozen files. Off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(COALESCE_WERROR)
  add_compile_options(-Werror)
endif()
if(COALESCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets for the loaders (tests/fuzz, run by tools/fuzz): every
# library instrumented for coverage and built with AddressSanitizer.
option(COALESCE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(COALESCE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "COALESCE_FUZZ=ON needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

# Debug information stays in .dwo files beside the objects instead of being
# copied into each of the ~35 test executables, which link every library
# (116 MB each, 3.4 GB a RelWithDebInfo tree; CI's three trees ran its
# machine out of disk), and what the executables keep is compressed: 12 MB
# each, 0.9 GB a tree. gdb and llvm-symbolizer read .dwo files; binutils'
# addr2line does not, nor do the sanitizers' reports, so a sanitized build
# keeps line tables only (-g1, all its reports need), compressed.
option(COALESCE_SPLIT_DWARF "Debug information in .dwo files, compressed in executables" ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(coalesce_debug_config "$<CONFIG:Debug,RelWithDebInfo>")
  if(COALESCE_SANITIZE OR COALESCE_FUZZ)
    add_compile_options($<${coalesce_debug_config}:-g1>)
  elseif(COALESCE_SPLIT_DWARF)
    add_compile_options($<${coalesce_debug_config}:-gsplit-dwarf>)
  endif()
  add_link_options($<${coalesce_debug_config}:LINKER:--compress-debug-sections=zlib>)
endif()

find_package(box2d REQUIRED)
find_package(mujoco REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)

# The Python module (tools/python) needs pybind11 and the interpreter whose
# site-packages hold it: Debian's /usr/bin/python3 unless Python3_EXECUTABLE
# names another. FindPython3 first, so pybind11 uses the same interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
option(COALESCE_PYTHON "Build the Python module (needs pybind11)" ${pybind11_FOUND})
if(COALESCE_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "COALESCE_PYTHON is ON but pybind11 was not found (apt install pybind11-dev python3-pybind11)")
  endif()
  # The module links the static libraries into a shared object, so they are
  # position-independent code (-fPIC; Debian's default -fPIE objects refer to
  # glibc data in a way a shared object cannot).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Every library includes from the repository root (#include "sim/world.h");
# installed, the same paths resolve under include/coalesce.
add_library(coalesce_options INTERFACE)
target_compile_options(coalesce_options INTERFACE -ffp-contract=off)
target_include_directories(coalesce_options INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/coalesce>)
target_compile_features(coalesce_options INTERFACE cxx_std_20)

add_subdirectory(allocation)
add_subdirectory(sim)
add_subdirectory(behaviors)
add_subdirectory(tools)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
  if(COALESCE_PYTHON)
    add_subdirectory(tools/python/tests)
  endif()
endif()
if(COALESCE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(tools/package/install.cmake)
