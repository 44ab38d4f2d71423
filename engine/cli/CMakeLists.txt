add_executable(clampsim main.cpp bench.cpp bench_obb.cpp bench_obbtree.cpp regression_test.cpp
               obbtree_command.cpp suite_command.cpp)
target_link_libraries(clampsim PRIVATE clampsim_lua clampsim_batch clampsim_geometry clampsim_clamp CLI11::CLI11
                      nlohmann_json::nlohmann_json clampsim_simbody)
target_compile_definitions(clampsim PRIVATE CLAMPSIM_VERSION="${PROJECT_VERSION}"
                           CLAMPSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")

# The bad-input table and the signal tests run the executable (tests/bad_input/cases.txt).
clampsim_add_test(bad_input_test SOURCES test/bad_input_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bad_input_test PRIVATE CLAMPSIM_EXE="$<TARGET_FILE:clampsim>")
add_dependencies(bad_input_test clampsim)
# A changed table rebuilds the test, so that its cases are discovered again.
set_source_files_properties(test/bad_input_test.cpp PROPERTIES OBJECT_DEPENDS
                            ${PROJECT_SOURCE_DIR}/tests/bad_input/cases.txt)
