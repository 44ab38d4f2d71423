add_library(clampsim_lua_data STATIC data_chunk.cpp)
target_link_libraries(clampsim_lua_data PUBLIC clampsim_common PkgConfig::LUA)
add_library(clampsim_lua STATIC lua_util.cpp drive_params_file.cpp module.cpp bind_sim.cpp
            bind_robot.cpp bind_clamp.cpp bind_control.cpp script.cpp scene_files.cpp
            bind_scene.cpp bind_monitor.cpp bind_render.cpp bind_report.cpp expectations.cpp
            bind_cartesian.cpp bind_human.cpp)
target_link_libraries(clampsim_lua PUBLIC clampsim_lua_data clampsim_sim clampsim_human clampsim_clamp clampsim_render PkgConfig::LUA)
target_compile_definitions(clampsim_lua PRIVATE CLAMPSIM_VERSION="${PROJECT_VERSION}")
add_subdirectory(test)
