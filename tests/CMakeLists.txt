# tests mirror the source tree: tests/<module>/<file>_test.cpp tests <module>/<file>.cpp
find_package(GTest REQUIRED)
include(GoogleTest)

# where the fixture onnxruntime_node_setup installs the export tests' ONNX runtime
set(HERD_ONNXRUNTIME_DIR ${CMAKE_BINARY_DIR}/onnxruntime-node)

# herd_test(NAME name SOURCES a.cpp ... LIBS lib ... [PROPERTIES p v ...]): one gtest executable
# registered with ctest
function(herd_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE HERD_SHARED_DIR="${HERD_SHARED_DIR}"
                             HERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HERD_BINARY_DIR="${CMAKE_BINARY_DIR}"
                             HERD_PROTOC="$<TARGET_FILE:protobuf::protoc>" HERD_ONNXRUNTIME_DIR="${HERD_ONNXRUNTIME_DIR}")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ${T_PROPERTIES} ENVIRONMENT "HERD_BIN=$<TARGET_FILE:herd>")
endfunction()

# the include rule of README "Modules and the include rule"
add_test(NAME include_rule COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rule.cmake)

# every tests/<module>/**/<name>_test.cpp is one executable, named <module>_<path>_<name>;
# tests may use every module (and MuJoCo, the reference)
set(HERD_TEST_LIBS mujoco::mujoco nlohmann_json::nlohmann_json fmt::fmt yaml-cpp PNG::PNG herd_eigen)
foreach(lib herd_base herd_sim herd_robot herd_terrain herd_curriculum herd_rl herd_runner herd_tools_support herd_tools_video)
  if(TARGET ${lib})
    list(APPEND HERD_TEST_LIBS ${lib})
  endif()
endforeach()
foreach(module base sim robot terrain curriculum rl tools)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp")
  foreach(src ${srcs})
    file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${src}")
    string(REGEX REPLACE "_test\\.cpp$" "" name "${rel}")
    string(REPLACE "/" "_" name "${name}")
    set(props "")
    if(name STREQUAL "rl_runner_export")
      # the ONNX runtime of the export tests, installed once into the build tree
      set(props FIXTURES_REQUIRED onnxruntime_node)
    endif()
    herd_test(NAME ${name} SOURCES ${src} LIBS ${HERD_TEST_LIBS} PROPERTIES ${props})
    if(TARGET herd)
      add_dependencies(${name} herd)  # tests of the CLI run the built herd (HERD_BIN)
    endif()
  endforeach()
endforeach()

# onnxruntime-node from the npm registry for rl_runner_export, cached under the build tree (its tests
# skip, naming the reason, when it cannot be installed)
add_test(NAME onnxruntime_node_setup COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/install_onnxruntime_node.sh ${HERD_ONNXRUNTIME_DIR})
set_tests_properties(onnxruntime_node_setup PROPERTIES FIXTURES_SETUP onnxruntime_node)

# the checker must name every planted violation of a fixture tree and accept its allowed includes
add_test(NAME include_rule_detects COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/include_rule
         -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/include_rule.cmake -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rule_detects.cmake)

# docs/examples/train_flat.cpp, quoted by the README's "Herd as a library": built, run with tiny
# settings, and compared with the README's block (the comparison must reject a block that differs)
add_executable(example_train_flat ${CMAKE_SOURCE_DIR}/docs/examples/train_flat.cpp)
target_link_libraries(example_train_flat PRIVATE herd_runner)
add_test(NAME example_train_flat COMMAND example_train_flat ${CMAKE_CURRENT_BINARY_DIR}/example_train_flat_run
         num_envs=16 max_iterations=2 num_threads=1 env.episode_length_s=1 ppo.num_mini_batches=2)
add_test(NAME readme_example COMMAND ${CMAKE_COMMAND} -DREADME=${CMAKE_SOURCE_DIR}/README.md
         -DEXAMPLE=${CMAKE_SOURCE_DIR}/docs/examples/train_flat.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake)
add_test(NAME readme_example_detects COMMAND ${CMAKE_COMMAND} -DREADME=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/readme_example/README.md
         -DEXAMPLE=${CMAKE_SOURCE_DIR}/docs/examples/train_flat.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake)
set_tests_properties(readme_example_detects PROPERTIES PASS_REGULAR_EXPRESSION "the README's block differs from")

# the libFuzzer harnesses (tests/fuzz/): their clang build beside this one, then 30 s of each
set(HERD_FUZZ_BUILD "${CMAKE_BINARY_DIR}/fuzz")
add_test(NAME fuzz_build COMMAND ${CMAKE_COMMAND} -DACTION=build -DSOURCE=${CMAKE_SOURCE_DIR} -DBUILD=${HERD_FUZZ_BUILD}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/smoke.cmake)
set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP herd_fuzz_build TIMEOUT 3600)
foreach(target urdf config checkpoint dynamics_line)
  add_test(NAME fuzz_smoke_${target} COMMAND ${CMAKE_COMMAND} -DACTION=run -DSOURCE=${CMAKE_SOURCE_DIR}
           -DBUILD=${HERD_FUZZ_BUILD} -DTARGET=${target} -DSECONDS=30 -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/smoke.cmake)
  set_tests_properties(fuzz_smoke_${target} PROPERTIES FIXTURES_REQUIRED herd_fuzz_build TIMEOUT 300)
endforeach()
