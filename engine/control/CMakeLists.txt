add_library(clampsim_control STATIC joint_controllers.cpp ccic.cpp principal_direction.cpp
            point_mass.cpp stability_monitor.cpp comparative_law.cpp
            momentum_observer.cpp cartesian_controller.cpp force_tracking.cpp contact_point.cpp)
target_link_libraries(clampsim_control PUBLIC clampsim_robot clampsim_geometry)
add_subdirectory(test)
