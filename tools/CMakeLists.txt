# tools: the herd CLI (flags in, library calls out), the benchmarks and their MuJoCo scenes

# tools/support/*.cpp: code shared by the CLI, the benchmarks and the tests (MuJoCo scenes, the bench)
file(GLOB HERD_TOOLS_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(herd_tools_support STATIC ${HERD_TOOLS_SUPPORT} ${CMAKE_CURRENT_SOURCE_DIR}/command.h)
set_target_properties(herd_tools_support PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(herd_tools_support PUBLIC ${CMAKE_SOURCE_DIR})
foreach(lib herd_sim herd_robot herd_terrain herd_curriculum herd_rl herd_runner)
  if(TARGET ${lib})
    target_link_libraries(herd_tools_support PUBLIC ${lib})
  endif()
endforeach()
target_link_libraries(herd_tools_support PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      PNG::PNG mujoco::mujoco Threads::Threads)

# tools/video/*.cpp: MuJoCo's renderer in an offscreen EGL context and the ffmpeg encoder; only the
# herd CLI and the tests link it (no module library links MuJoCo or OpenGL)
find_package(OpenGL REQUIRED COMPONENTS EGL)
file(GLOB HERD_TOOLS_VIDEO CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/video/*.cpp)
add_library(herd_tools_video STATIC ${HERD_TOOLS_VIDEO})
target_include_directories(herd_tools_video PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_tools_video PUBLIC herd_tools_support mujoco::mujoco OpenGL::EGL)

file(GLOB HERD_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(herd ${HERD_TOOLS_SOURCES})
target_include_directories(herd PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(herd PRIVATE herd_tools_support herd_tools_video herd_mpi)

# Google Benchmark executables: tools/bench/<name>.cpp -> herd_bench_<name>
find_package(benchmark REQUIRED)
file(GLOB HERD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(src ${HERD_BENCH_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(herd_bench_${stem} ${src})
  target_include_directories(herd_bench_${stem} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(herd_bench_${stem} PRIVATE herd_tools_support benchmark::benchmark)
endforeach()
