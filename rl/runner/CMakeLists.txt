# rl/runner: the training runner (config, training loop, stage log, evaluation, experiment grid,
# simulator rollout); uses sim, robot, terrain, rl, rl/ppo and curriculum; no MuJoCo
file(GLOB HERD_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_runner STATIC ${HERD_RUNNER_SOURCES})
target_include_directories(herd_runner PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_runner PUBLIC herd_rl herd_curriculum herd_terrain herd_robot herd_sim
                      yaml-cpp nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
# config.cpp and experiment.cpp find the task configs (rl/tasks/*.yaml) and tools/plot_experiment.py
# under the source tree
target_compile_definitions(herd_runner PRIVATE HERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
