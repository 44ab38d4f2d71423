add_library(clampsim_sim STATIC simulation.cpp csv_log.cpp clamp_monitor.cpp run_guard.cpp)
target_link_libraries(clampsim_sim PUBLIC clampsim_control clampsim_robot clampsim_contact clampsim_scene
                      clampsim_clamp
                      clampsim_report
                      PRIVATE nlohmann_json::nlohmann_json)
add_subdirectory(test)
