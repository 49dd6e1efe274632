cmake_minimum_required(VERSION 3.25)
project(fitconnect VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Curve reconstruction from unordered noisy 2D points (FitConnect)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Floating-point expressions are never contracted into fused multiply-adds: a fused a*b+c rounds
# once where the source rounds twice, so results would depend on the instruction set compiled for.
# With it, a build for this machine's CPU (FITCONNECT_NATIVE) gives the same outputs, bit for bit,
# as the portable one (docs/performance.md, fourteenth round).
add_compile_options(-ffp-contract=off)
# Off by default: the binaries then run on any x86-64. scripts/setup.sh turns it on, as it builds
# for the machine it runs on (about 5 % faster on this VM's AVX-512 CPU). Applies to every target,
# so all translation units agree on the vector width Eigen is compiled for.
option(FITCONNECT_NATIVE "Compile for the building machine's CPU (-march=native); results unchanged" OFF)
if(FITCONNECT_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native FITCONNECT_HAS_MARCH_NATIVE)
  if(FITCONNECT_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  else()
    message(WARNING "fitconnect: FITCONNECT_NATIVE is on, but ${CMAKE_CXX_COMPILER} does not "
                    "accept -march=native; building for the default target")
  endif()
endif()

option(FITCONNECT_BUILD_TESTS "Build the tests" ON)
option(FITCONNECT_BUILD_CLI "Build the fitconnect command-line tool" ON)
option(FITCONNECT_BUILD_BENCH "Build the benchmarks" ON)
option(FITCONNECT_BUILD_RENDER "Build the cairo renderer" ON)
# libFuzzer harnesses under fuzz/ (clang only; scripts/fuzz.sh configures build-fuzz/ with it).
option(FITCONNECT_BUILD_FUZZ "Build the libFuzzer harnesses (requires clang)" OFF)
if(FITCONNECT_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FITCONNECT_BUILD_FUZZ needs clang as CMAKE_CXX_COMPILER (libFuzzer), "
                        "e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every target is instrumented for coverage and checked by ASan and UBSan; the harnesses add
  # libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The Python module is on by default when pybind11 and an interpreter with headers and NumPy are
# found. Pick the interpreter with -DPython3_EXECUTABLE=/path/to/python3 (scripts/setup.sh passes
# Debian's /usr/bin/python3, since the first python3 on PATH may lack NumPy).
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(_fitconnect_python_default OFF)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE _fitconnect_numpy_missing OUTPUT_QUIET ERROR_QUIET)
  if(pybind11_FOUND AND NOT _fitconnect_numpy_missing)
    set(_fitconnect_python_default ON)
  endif()
endif()
option(FITCONNECT_BUILD_PYTHON "Build the Python module fitconnect (pybind11)" ${_fitconnect_python_default})
if(NOT FITCONNECT_BUILD_PYTHON)
  message(STATUS "fitconnect: Python module off (needs pybind11, Python 3 headers and NumPy; "
                 "interpreter: ${Python3_EXECUTABLE}; choose one with -DPython3_EXECUTABLE=...)")
endif()
set(FITCONNECT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Shared test data (tests that need it skip when it is absent)")

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings live on a private interface target so consumers never inherit them.
add_library(fitconnect_warnings INTERFACE)
target_compile_options(fitconnect_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion)

add_library(fitconnect)
add_library(fitconnect::fitconnect ALIAS fitconnect)
set_target_properties(fitconnect PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} EXPORT_NAME fitconnect)
target_compile_features(fitconnect PUBLIC cxx_std_20)
target_include_directories(fitconnect
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fitconnect
  PUBLIC Threads::Threads
  PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nanoflann::nanoflann>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:fitconnect_warnings>)
target_compile_definitions(fitconnect PRIVATE FITCONNECT_VERSION="${PROJECT_VERSION}")

add_subdirectory(src/core)
add_subdirectory(src/io)
add_subdirectory(src/sample)
add_subdirectory(src/metrics)

if(FITCONNECT_BUILD_RENDER)
  add_subdirectory(src/render)
endif()
if(FITCONNECT_BUILD_CLI)
  add_subdirectory(apps/fitconnect)
endif()
if(FITCONNECT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FITCONNECT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FITCONNECT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FITCONNECT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install(EXPORT): find_package(fitconnect) for consumer projects ----
include(CMakePackageConfigHelpers)
install(TARGETS fitconnect EXPORT fitconnectTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fitconnect DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fitconnectTargets NAMESPACE fitconnect::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fitconnect)
configure_package_config_file(cmake/fitconnectConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fitconnectConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fitconnect)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fitconnectConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fitconnectConfig.cmake ${PROJECT_BINARY_DIR}/fitconnectConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fitconnect)
