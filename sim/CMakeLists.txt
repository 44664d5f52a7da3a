# sim: the simulator core; depends on no other Herd module but base
file(GLOB HERD_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_library(herd_sim STATIC ${HERD_SIM_SOURCES})
target_include_directories(herd_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_sim PUBLIC herd_base herd_eigen fcl SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense Threads::Threads)
