add_library(clampsim_scene STATIC body_parts.cpp)
target_link_libraries(clampsim_scene PUBLIC clampsim_contact clampsim_common Eigen3::Eigen)
