# terrain: heightfield generators, the layout of fields, the height scan, pictures and MuJoCo
# export; includes only sim (and libpng)
file(GLOB HERD_TERRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_terrain STATIC ${HERD_TERRAIN_SOURCES})
target_include_directories(herd_terrain PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_terrain PUBLIC herd_sim PNG::PNG)
