cmake_minimum_required(VERSION 3.20)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/liex/version.hpp liex_version_line REGEX "define LIEX_VERSION_STRING")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" liex_version "${liex_version_line}")
project(liex VERSION ${liex_version} DESCRIPTION "Lie-group skeletal pose estimation, tracking and action recognition" LANGUAGES CXX)

# Tests, examples and benchmarks are built by default only when liex is the top-level project.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(LIEX_TOP_LEVEL ON)
else()
  set(LIEX_TOP_LEVEL OFF)
endif()

option(LIEX_BUILD_TESTS "Build the liex test suite" ${LIEX_TOP_LEVEL})
option(LIEX_BUILD_EXAMPLES "Build the liex example programs" ${LIEX_TOP_LEVEL})
option(LIEX_BUILD_BENCHMARKS "Build the liex Google Benchmark programs" ${LIEX_TOP_LEVEL})
option(LIEX_WERROR "Treat compiler warnings as errors in liex's own targets" OFF)
option(LIEX_SANITIZE "Build liex's own targets with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIEX_INSTALL "Generate the install target" ${LIEX_TOP_LEVEL})
option(LIEX_WITH_CNN "Build the paper's CNN baseline (examples/baselines, needs LibTorch: apt-get install libtorch-dev)" OFF)
set(LIEX_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the real datasets (nyu/, bii/, utkinect/, florence3d/); tests skip when absent")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_library(liex INTERFACE)
add_library(liex::liex ALIAS liex)
target_include_directories(liex INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(liex INTERFACE cxx_std_20)
target_link_libraries(liex INTERFACE Eigen3::Eigen PNG::PNG nlohmann_json::nlohmann_json Threads::Threads)

# Skeleton description files shipped with the library (installed next to the headers' data).
set(LIEX_SKELETON_DIR_BUILD "${PROJECT_SOURCE_DIR}/data/skeletons")

if(LIEX_INSTALL)
  install(TARGETS liex EXPORT liexTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY data/skeletons DESTINATION ${CMAKE_INSTALL_DATADIR}/liex)
  install(EXPORT liexTargets NAMESPACE liex:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/liex)
  configure_package_config_file(cmake/liexConfig.cmake.in
    ${PROJECT_BINARY_DIR}/liexConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/liex
    PATH_VARS CMAKE_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/liexConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/liexConfig.cmake ${PROJECT_BINARY_DIR}/liexConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/liex)
endif()

# Flags for liex's own programs (tests, examples, benchmarks); the INTERFACE target itself imposes none.
add_library(liex_dev_flags INTERFACE)
target_compile_options(liex_dev_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(LIEX_WERROR)
  target_compile_options(liex_dev_flags INTERFACE -Werror)
endif()
if(LIEX_SANITIZE)
  target_compile_options(liex_dev_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(liex_dev_flags INTERFACE -fsanitize=address,undefined)
endif()
target_compile_definitions(liex_dev_flags INTERFACE
  LIEX_DEFAULT_DATA_DIR="${LIEX_DATA_DIR}"
  LIEX_DEFAULT_SKELETON_DIR="${LIEX_SKELETON_DIR_BUILD}")

# The CNN baseline: the only part of the project that uses LibTorch (the header-only library never does).
if(LIEX_WITH_CNN)
  find_package(Torch REQUIRED)
  add_subdirectory(examples/baselines)
endif()

if(LIEX_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LIEX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LIEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
