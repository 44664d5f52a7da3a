# tests/fuzz: libFuzzer harnesses of the loaders of outside input (the top-level HERD_FUZZ build,
# clang, HERD_SIMD=off): the product sources they reach, built with the fuzzer's coverage, ASan and
# UBSan (any UB aborts) and with assertions on (Eigen's bounds checks). tests/fuzz/smoke.cmake
# configures, builds and runs them from the tests build.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_library(HERD_DNNL_LIB dnnl REQUIRED)

set(herd_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_compile_options(-fsanitize=fuzzer-no-link ${herd_fuzz_sanitizers} -fno-omit-frame-pointer -gline-tables-only -O1 -UNDEBUG)
add_link_options(${herd_fuzz_sanitizers})

get_target_property(herd_fuzz_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)

# what the harnesses call, and what that calls (a static library: the linker takes what is used)
set(herd_fuzz_sources
    base/format.cpp base/sections.cpp base/thread_pool.cpp
    sim/model.cpp sim/kinematics.cpp sim/dynamics.cpp
    robot/urdf.cpp robot/urdf_write.cpp robot/xml_scan.cpp
    sim/heightfield.cpp sim/collision.cpp sim/collision_fcl.cpp terrain/generators.cpp terrain/layout.cpp
    curriculum/curriculum.cpp curriculum/task_space.cpp curriculum/strategy.cpp curriculum/task_stats.cpp
    rl/locomotion_mdp.cpp rl/runner/config.cpp
    tools/support/dynamics_input.cpp)
file(GLOB herd_fuzz_ppo_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/rl/ppo/*.cpp)
list(TRANSFORM herd_fuzz_sources PREPEND ${CMAKE_SOURCE_DIR}/)
add_library(herd_fuzz_product STATIC ${herd_fuzz_sources} ${herd_fuzz_ppo_sources})
target_include_directories(herd_fuzz_product PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(herd_fuzz_product SYSTEM PUBLIC ${herd_fuzz_eigen_inc})
target_compile_definitions(herd_fuzz_product PUBLIC HERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(herd_fuzz_product PUBLIC urdfdom::urdfdom_model console_bridge::console_bridge fcl yaml-cpp
                      nlohmann_json::nlohmann_json ${HERD_DNNL_LIB} gomp Threads::Threads)

foreach(target urdf config checkpoint dynamics_line)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE herd_fuzz_product)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# writes corpus/checkpoint/'s seeds (run by hand when the checkpoint format changes)
add_executable(fuzz_checkpoint_seed checkpoint_seed.cpp)
target_link_libraries(fuzz_checkpoint_seed PRIVATE herd_fuzz_product)

# the unit tests of the modules compiled here, linked with these ASan / UBSan objects (not built by
# default: ninja -C <build>/fuzz sanitized_tests, then ctest --test-dir <build>/fuzz/tests/fuzz)
find_package(GTest)
if(GTest_FOUND)
  set(herd_sanitized_tests base/format base/sections base/thread_pool robot/urdf robot/urdf_write robot/xml_scan
      rl/runner/config)
  file(GLOB herd_ppo_tests CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/rl/ppo/*_test.cpp)
  list(TRANSFORM herd_ppo_tests REPLACE "_test\\.cpp$" "")
  add_custom_target(sanitized_tests)
  enable_testing()
  foreach(t ${herd_sanitized_tests} ${herd_ppo_tests})
    string(REPLACE "/" "_" name "sanitized_${t}")
    add_executable(${name} EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/tests/${t}_test.cpp)
    target_link_libraries(${name} PRIVATE herd_fuzz_product GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE HERD_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
                               HERD_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
    add_dependencies(sanitized_tests ${name})
    add_test(NAME ${name} COMMAND ${name})
  endforeach()
endif()
