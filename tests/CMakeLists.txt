# tests mirror the source tree: tests/<module>/<file>_test.cpp tests <module>/<file>.cpp
find_package(GTest REQUIRED)
include(GoogleTest)

# herd_test(NAME name SOURCES a.cpp ... LIBS lib ...): one gtest executable registered with ctest
function(herd_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE HERD_SHARED_DIR="${HERD_SHARED_DIR}"
                             HERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HERD_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HERD_BIN=$<TARGET_FILE:herd>")
endfunction()

# the include rule of README "Modules and the include rule"
add_test(NAME include_rule COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rule.cmake)

foreach(module sim robot terrain curriculum rl tools)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

# the checker must reject a tree with a planted violation
add_test(NAME include_rule_detects COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/include_rule -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rule.cmake)
set_tests_properties(include_rule_detects PROPERTIES WILL_FAIL TRUE)
