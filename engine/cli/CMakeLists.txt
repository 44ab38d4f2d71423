add_executable(clampsim main.cpp bench.cpp bench_obb.cpp bench_obbtree.cpp bench_integrators.cpp regression_test.cpp
               obbtree_command.cpp suite_command.cpp ablation_table.cpp)
target_link_libraries(clampsim PRIVATE clampsim_lua clampsim_batch clampsim_geometry clampsim_clamp CLI11::CLI11
                      nlohmann_json::nlohmann_json clampsim_simbody)
target_compile_definitions(clampsim PRIVATE CLAMPSIM_VERSION="${PROJECT_VERSION}")

# The MuJoCo peer of the benchmarks, in its own library so that only the benchmark sees MuJoCo.
# Found by header and library: Debian 12's mujocoConfig.cmake names /usr/include/libqhull_r/,
# which libmujoco-dev does not pull in, and CMake rejects the imported target without it.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_library(clampsim_bench_mujoco STATIC bench_mujoco.cpp)
  target_include_directories(clampsim_bench_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(clampsim_bench_mujoco PRIVATE ${MUJOCO_LIBRARY})
  message(STATUS "clampsim: MuJoCo found, the benchmarks compare with it")
else()
  add_library(clampsim_bench_mujoco STATIC bench_mujoco_none.cpp)
  message(STATUS "clampsim: MuJoCo not found, the benchmarks run without it")
endif()
target_include_directories(clampsim_bench_mujoco PRIVATE ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(clampsim PRIVATE clampsim_bench_mujoco)

clampsim_add_test(cli_ablation_table_test SOURCES test/ablation_table_test.cpp ablation_table.cpp
                  LIBS nlohmann_json::nlohmann_json clampsim_common)

# The bad-input table and the signal tests run the executable (tests/bad_input/cases.txt).
clampsim_add_test(bad_input_test SOURCES test/bad_input_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bad_input_test PRIVATE CLAMPSIM_EXE="$<TARGET_FILE:clampsim>")
add_dependencies(bad_input_test clampsim)
# Every long-running command under every catchable signal, SIGKILL, and the folder lock.
clampsim_add_test(signal_matrix_test SOURCES test/signal_matrix_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(signal_matrix_test PRIVATE CLAMPSIM_EXE="$<TARGET_FILE:clampsim>")
add_dependencies(signal_matrix_test clampsim)
# A changed table rebuilds the test, so that its cases are discovered again.
set_source_files_properties(test/bad_input_test.cpp PROPERTIES OBJECT_DEPENDS
                            ${PROJECT_SOURCE_DIR}/tests/bad_input/cases.txt)
