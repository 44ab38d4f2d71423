# Orocos KDL exports plain variables (no target): the library name and its include dirs.
clampsim_add_test(robot_kdl_reference_test SOURCES kdl_reference_test.cpp
                  LIBS clampsim_robot clampsim_urdfdom ${orocos_kdl_LIBRARIES})
target_include_directories(robot_kdl_reference_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
clampsim_add_test(robot_description_test SOURCES robot_description_test.cpp LIBS clampsim_robot)
clampsim_add_test(robot_inverse_kinematics_test SOURCES inverse_kinematics_test.cpp LIBS clampsim_robot)
