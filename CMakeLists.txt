cmake_minimum_required(VERSION 3.25)
project(fitconnect VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Curve reconstruction from unordered noisy 2D points (FitConnect)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FITCONNECT_BUILD_TESTS "Build the tests" ON)
option(FITCONNECT_BUILD_CLI "Build the fitconnect command-line tool" ON)
option(FITCONNECT_BUILD_BENCH "Build the benchmarks" ON)
option(FITCONNECT_BUILD_RENDER "Build the cairo renderer" ON)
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
if(FITCONNECT_BUILD_BENCH)
  add_subdirectory(bench)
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
