add_executable(clampsim main.cpp bench.cpp bench_obb.cpp bench_obbtree.cpp regression_test.cpp
               obbtree_command.cpp suite_command.cpp)
target_link_libraries(clampsim PRIVATE clampsim_lua clampsim_batch clampsim_geometry clampsim_clamp CLI11::CLI11
                      nlohmann_json::nlohmann_json clampsim_simbody)
target_compile_definitions(clampsim PRIVATE CLAMPSIM_VERSION="${PROJECT_VERSION}")
