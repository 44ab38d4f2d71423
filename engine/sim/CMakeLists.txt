add_library(clampsim_sim STATIC simulation.cpp scene_assembly.cpp scene_human.cpp integrator.cpp summary.cpp
            signals.cpp robot_signals.cpp contact_signals.cpp controller_signals.cpp
            clamp_signals.cpp truth_signals.cpp human_signals.cpp clamp_truth.cpp csv_log.cpp clamp_monitor.cpp clamp_oracle.cpp
            run_guard.cpp contact_point_tree.cpp stiffness.cpp human_placement.cpp)
target_link_libraries(clampsim_sim PUBLIC clampsim_control clampsim_robot clampsim_contact clampsim_scene
                      clampsim_human
                      clampsim_clamp
                      clampsim_report
                      PRIVATE nlohmann_json::nlohmann_json)
add_subdirectory(test)
