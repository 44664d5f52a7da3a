cmake_minimum_required(VERSION 3.25)
project(herd VERSION 0.1.0 LANGUAGES C CXX)

# build options in the spirit of Box2D and Jolt
# the default SIMD level is the building machine's: what the compiler's -march=native enables
# (a binary built for AVX-512 stops with "Illegal instruction" on an AVX2-only CPU)
if(NOT DEFINED CACHE{HERD_SIMD})
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -dM -E -x c++ /dev/null
                  OUTPUT_VARIABLE herd_native_macros ERROR_QUIET RESULT_VARIABLE herd_native_rc)
  set(herd_simd_default "off")
  if(herd_native_rc EQUAL 0 AND herd_native_macros MATCHES "__AVX512F__" AND herd_native_macros MATCHES "__AVX512DQ__"
     AND herd_native_macros MATCHES "__AVX512VL__" AND herd_native_macros MATCHES "__AVX512BW__")
    set(herd_simd_default "avx512")
  elseif(herd_native_rc EQUAL 0 AND herd_native_macros MATCHES "__AVX2__" AND herd_native_macros MATCHES "__FMA__"
         AND herd_native_macros MATCHES "__BMI2__")
    set(herd_simd_default "avx2")
  endif()
  message(STATUS "HERD_SIMD: ${herd_simd_default} (this machine's; -DHERD_SIMD=avx512|avx2|off overrides)")
endif()
set(HERD_SIMD "${herd_simd_default}" CACHE STRING "SIMD level of the lane type: avx512 | avx2 | off")
set_property(CACHE HERD_SIMD PROPERTY STRINGS avx512 avx2 off)
option(HERD_WERROR "Treat warnings as errors" OFF)
option(HERD_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(HERD_NAN_POISON "Fill scratch memory with NaN (debug aid)" OFF)
option(HERD_TESTS "Build the tests" ON)
# a build of its own (clang, HERD_SIMD=off): the libFuzzer harnesses of tests/fuzz/ and nothing else
option(HERD_FUZZ "Build only the libFuzzer harnesses (tests/fuzz/; clang, HERD_SIMD=off)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# no FMA contraction: the scalar float path and the lanes must agree bit for bit
add_compile_options(-ffp-contract=off -Wall -Wextra)
# GCC 12's basic-block SLP vectorizer fuses a*b +- c into vfmaddsub despite -ffp-contract=off (seen
# in the quaternion product: the scalar float path then differs from the lanes); turn it off
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-tree-slp-vectorize)
endif()
if(HERD_SIMD STREQUAL "avx512")
  # -mprefer-vector-width=256: GCC 12.2's SLP vectorizer at 512 bits miscompiles constant arrays with
  # a zero tail (double a[8] = {3,3,3,3,3,3,0,0} becomes eight 3s); explicit simd types stay 512-bit.
  # tests/sim/compiler_test.cpp holds the reproducer.
  add_compile_options(-mavx512f -mavx512dq -mavx512vl -mavx512bw -mavx2 -mfma -mbmi2 -mprefer-vector-width=256)
elseif(HERD_SIMD STREQUAL "avx2")
  add_compile_options(-mavx2 -mfma -mbmi2)
elseif(NOT HERD_SIMD STREQUAL "off")
  message(FATAL_ERROR "HERD_SIMD must be avx512, avx2 or off, not '${HERD_SIMD}'")
endif()
if(HERD_WERROR)
  add_compile_options(-Werror)
endif()
if(HERD_SANITIZE)
  # any undefined behaviour aborts (fails the test) instead of printing and going on
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HERD_NAN_POISON)
  add_compile_definitions(HERD_NAN_POISON=1)
endif()

if(HERD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT HERD_SIMD STREQUAL "off" OR HERD_SANITIZE)
    message(FATAL_ERROR "HERD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14), -DHERD_SIMD=off and no "
                        "HERD_SANITIZE (the harnesses bring their own sanitizers)")
  endif()
  add_subdirectory(tests/fuzz)
  return()
endif()

# dependencies: Debian 12 packages (tools/herd.sh installs them)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(fcl REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(mujoco REQUIRED)  # its imported target names /usr/include/libqhull_r: libqhull-dev
find_package(Protobuf REQUIRED)  # TensorBoard event messages (rl/runner), ONNX's protobuf classes
find_package(Boost REQUIRED)     # Boost.CRC: TFRecord's CRC-32C
find_package(ONNX REQUIRED)      # libonnx-dev: the ONNX model classes and checker (herd export)

# Eigen as a SYSTEM include: its AVX-512 PacketMath warns under -Wall
get_target_property(HERD_EIGEN_INC Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_library(herd_eigen INTERFACE)
target_include_directories(herd_eigen SYSTEM INTERFACE ${HERD_EIGEN_INC})

# where the shared/ folder beside the checkout sits (the upstream ANYmal D; tests that need it skip when it is absent)
set(HERD_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the checkout")

# modules, bottom-up; see README "Modules and the include rule"
foreach(module base sim robot terrain curriculum rl rl/runner mpi tools)
  if(EXISTS "${CMAKE_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

if(HERD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
