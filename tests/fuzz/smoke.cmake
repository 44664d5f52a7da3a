# The fuzz harnesses from the tests build (ctest): ACTION=build configures (once) and builds the
# clang fuzz build in BUILD; ACTION=run runs fuzz_<TARGET> for SECONDS on a scratch corpus seeded from
# SOURCE/tests/fuzz/corpus/<TARGET> (every input there, the regressions included, runs first).
# A crash, a leak, UB, more than 2 GiB or over 25 s on one input (wall clock: the machine may be
# loaded) fails the test.
if(ACTION STREQUAL "build")
  if(NOT EXISTS "${BUILD}/build.ninja")
    find_program(clang clang++-14 REQUIRED)
    find_program(clang_c clang-14 REQUIRED)
    find_program(ccache ccache)
    set(launcher "")
    if(ccache)
      set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${ccache}")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD} -G Ninja -DCMAKE_BUILD_TYPE=Release
                            -DCMAKE_CXX_COMPILER=${clang} -DCMAKE_C_COMPILER=${clang_c} -DHERD_FUZZ=ON
                            -DHERD_SIMD=off ${launcher}
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "configuring the fuzz build in ${BUILD} failed")
    endif()
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the fuzz harnesses in ${BUILD} failed")
  endif()
elseif(ACTION STREQUAL "run")
  set(scratch "${BUILD}/corpus/${TARGET}")
  file(MAKE_DIRECTORY "${scratch}" "${BUILD}/artifacts")
  execute_process(COMMAND ${BUILD}/tests/fuzz/fuzz_${TARGET} -max_total_time=${SECONDS} -timeout=25
                          -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${BUILD}/artifacts/${TARGET}-
                          ${scratch} ${SOURCE}/tests/fuzz/corpus/${TARGET}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fuzz_${TARGET} failed (${rc}); the input is in ${BUILD}/artifacts/")
  endif()
else()
  message(FATAL_ERROR "ACTION must be build or run")
endif()
