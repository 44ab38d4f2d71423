add_library(clampsim_contact STATIC contact_law.cpp collision_world.cpp contact_model.cpp)
target_link_libraries(clampsim_contact PUBLIC clampsim_common Eigen3::Eigen
                      PRIVATE clampsim_geometry clampsim_robot clampsim_simbody PkgConfig::ODE)
add_subdirectory(test)
