# curriculum: task spaces, per-task statistics, LP-ACRL and its baselines, EPTE-SP metrics;
# std only (no Eigen); of Herd it includes base only (it sees task ids and episode statistics, nothing else)
file(GLOB HERD_CURRICULUM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_curriculum STATIC ${HERD_CURRICULUM_SOURCES})
target_include_directories(herd_curriculum PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_curriculum PUBLIC herd_base)
