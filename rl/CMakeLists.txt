# rl: the locomotion task (uses sim, robot, terrain) and rl/ppo/ (uses only base)
file(GLOB HERD_RL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ppo/*.cpp)
add_library(herd_rl STATIC ${HERD_RL_SOURCES})
target_include_directories(herd_rl PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_rl PUBLIC herd_base herd_eigen)

# ppo.backend onednn: Debian's oneDNN 2.6 (OpenMP runtime); libgomp for omp_set_num_threads, each chunk's
# call single-threaded on Herd's pool (rl/ppo/onednn.h)
find_library(HERD_DNNL_LIB dnnl REQUIRED)
target_link_libraries(herd_rl PUBLIC ${HERD_DNNL_LIB} gomp)

# threads: PPO cuts the MLP products into chunks on the caller's base::ThreadPool, each chunk running a
# sequential product. Not OpenMP: -fopenmp in only some translation units would give two different
# bodies of the same Eigen GEMM templates (an ODR violation across the statically linked modules),
# and libgomp's spinning waits take the cores from other work.

# the locomotion task (rl/*.cpp) needs the simulator modules; rl/ppo/ does not
foreach(lib herd_sim herd_robot herd_terrain)
  if(TARGET ${lib})
    target_link_libraries(herd_rl PUBLIC ${lib})
  endif()
endforeach()

# GCC 12 warns inside Eigen's AVX-512 GEMM packing (gemm_pack_lhs, through its intrinsics headers)
target_compile_options(herd_rl PRIVATE -Wno-maybe-uninitialized)
