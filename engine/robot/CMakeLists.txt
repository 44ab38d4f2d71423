add_library(clampsim_robot STATIC robot_description.cpp simbody_builder.cpp rigid_model.cpp robot.cpp
            inverse_kinematics.cpp)
target_link_libraries(clampsim_robot PUBLIC clampsim_common Eigen3::Eigen clampsim_simbody
                      PRIVATE clampsim_urdfdom)
add_subdirectory(test)
