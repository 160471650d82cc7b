cmake_minimum_required(VERSION 3.20)
project(eva VERSION 0.1.0 LANGUAGES CXX)

# Offline analysis of quadrotor trajectories with a re-implementation of the
# EVA planner (ICRA 2021). See README.md.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EVA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EVA_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
# Sanitizers for eva's own code and tests, e.g. -DEVA_SANITIZE=address,undefined
# (scripts/test.sh --sanitize). Undefined behaviour is fatal, not a warning.
set(EVA_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (empty: none)")
if(EVA_SANITIZE)
  add_compile_options(-fsanitize=${EVA_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # Eigen stops trusting malloc's alignment under AddressSanitizer and switches
  # to its own aligned allocation, while Debian's libceres (built without it)
  # uses malloc: matrices allocated in Ceres and freed in eva (GradientChecker's
  # results) then look like overflows. Keep eva's Eigen ABI the same as
  # Ceres'; malloc under ASan aligns to 16 bytes on x86-64, which is what
  # Eigen needs without AVX.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=${EVA_SANITIZE})
endif()

# A few hot loops are compiled twice, for the baseline x86-64 and for AVX2,
# the CPU picking one at load time (lib/common/include/eva/common/avx2_clone.h).
# OFF builds the baseline code alone: scripts/test.sh --sanitize does, so
# that the suite also runs the code an AVX2 machine never takes.
option(EVA_AVX2_CLONES "Also compile the hot loops for AVX2 (x86-64, GCC)" ON)
if(NOT EVA_AVX2_CLONES)
  add_compile_definitions(EVA_NO_AVX2_CLONES)
endif()

# libFuzzer targets for the parsers (tests/fuzz; clang only; scripts/fuzz.sh):
# eva's code is instrumented for coverage and checked by AddressSanitizer and
# UndefinedBehaviorSanitizer, and only the library and the targets are built.
option(EVA_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(EVA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EVA_FUZZ needs clang: CXX=clang++ cmake -DEVA_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # See EVA_SANITIZE above.
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
# PCL's CMake config fails on VTK's MPI target on Debian; its pkg-config file works.
pkg_check_modules(PCL_IO REQUIRED IMPORTED_TARGET pcl_io)
pkg_check_modules(OCTOMAP REQUIRED IMPORTED_TARGET octomap)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
# MCAP chunks (lz4 frames, zstd) and CRCs (zlib).
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
# ROS1 bags through Debian's rosbag_storage. Its pkg-config file requires
# pluginlib, which has none, so the library is assembled by hand: the headers
# of rosbag_storage include those of pluginlib, class_loader, rcpputils,
# rcutils and ament_index_cpp from their own folders.
find_library(ROSBAG_STORAGE_LIB rosbag_storage REQUIRED)
find_library(ROSCPP_SERIALIZATION_LIB roscpp_serialization REQUIRED)
find_library(ROSTIME_LIB rostime REQUIRED)
find_library(CPP_COMMON_LIB cpp_common REQUIRED)
find_library(CONSOLE_BRIDGE_LIB console_bridge REQUIRED)
# eva checks a bag's chunks before rosbag reads them, decompressing them as it
# does (both libraries come with librosbag-storage-dev).
find_library(ROSLZ4_LIB roslz4 REQUIRED)
find_library(BZ2_LIB bz2 REQUIRED)
add_library(eva_rosbag INTERFACE)
target_include_directories(eva_rosbag SYSTEM INTERFACE
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils
  /usr/include/rcutils /usr/include/ament_index_cpp)
target_link_libraries(eva_rosbag INTERFACE ${ROSBAG_STORAGE_LIB} ${ROSCPP_SERIALIZATION_LIB}
  ${ROSTIME_LIB} ${CPP_COMMON_LIB} ${CONSOLE_BRIDGE_LIB} ${ROSLZ4_LIB} ${BZ2_LIB})

set(EVA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

add_subdirectory(lib)
if(EVA_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(cli)

if(EVA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/fuzz)
endif()
option(EVA_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(EVA_BUILD_PYTHON)
  add_subdirectory(python)
endif()
