# rl/runner: the training runner (config, training loop, stage log, evaluation, experiment grid,
# simulator rollout, TensorBoard event files, ONNX export); uses sim, robot, terrain, rl, rl/ppo and
# curriculum; no MuJoCo

# the Event / Summary messages of the TensorBoard event files, generated under the build tree as
# rl/runner/tensorboard_event.pb.{h,cc}
set(HERD_TB_PROTO ${CMAKE_CURRENT_SOURCE_DIR}/tensorboard_event.proto)
set(HERD_TB_GEN ${CMAKE_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${HERD_TB_GEN}/rl/runner/tensorboard_event.pb.cc ${HERD_TB_GEN}/rl/runner/tensorboard_event.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HERD_TB_GEN}
  COMMAND protobuf::protoc --proto_path=${CMAKE_SOURCE_DIR} --cpp_out=${HERD_TB_GEN} ${HERD_TB_PROTO}
  DEPENDS ${HERD_TB_PROTO} protobuf::protoc
  COMMENT "protoc: rl/runner/tensorboard_event.proto")

file(GLOB HERD_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_runner STATIC ${HERD_RUNNER_SOURCES} ${HERD_TB_GEN}/rl/runner/tensorboard_event.pb.cc)
target_include_directories(herd_runner PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(herd_runner SYSTEM PRIVATE ${HERD_TB_GEN})
target_link_libraries(herd_runner PUBLIC herd_rl herd_curriculum herd_terrain herd_robot herd_sim
                      yaml-cpp nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
target_link_libraries(herd_runner PRIVATE protobuf::libprotobuf Boost::headers onnx)
# config.cpp and experiment.cpp find the task configs (rl/tasks/*.yaml) and tools/plot_experiment.py
# under the source tree
target_compile_definitions(herd_runner PRIVATE HERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
