add_library(clampsim_batch STATIC sweep.cpp results.cpp runner.cpp)
target_link_libraries(clampsim_batch PUBLIC clampsim_common nlohmann_json::nlohmann_json
                      PRIVATE clampsim_lua_data PkgConfig::LUA)
add_subdirectory(test)
