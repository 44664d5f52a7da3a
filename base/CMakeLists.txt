# base: the bottom module, std only; every module may include it
file(GLOB HERD_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_base STATIC ${HERD_BASE_SOURCES})
target_include_directories(herd_base PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_base PUBLIC Threads::Threads)
