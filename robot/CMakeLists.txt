# robot: URDF -> sim::Model, Herd's ANYmal D description, the actuator model; uses only sim
file(GLOB HERD_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_robot STATIC ${HERD_ROBOT_SOURCES})
target_include_directories(herd_robot PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_robot PUBLIC herd_sim urdfdom::urdfdom_model console_bridge::console_bridge)
# robot/anymal_d.cpp finds the shipped description under the source tree
target_compile_definitions(herd_robot PRIVATE HERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
