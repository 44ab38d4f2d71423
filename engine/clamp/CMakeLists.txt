# OBB geometry for clamping identification: the separating-axis overlap test, the SAT distance
# approximation (thesis Alg. 3), exact references (FCL GJK, corner enumeration) and the thesis'
# random-pair evaluation. Independent of Simbody.
add_library(clampsim_clamp STATIC
  obb.cpp
  obb_distance.cpp
  obb_fcl.cpp
  obb_evaluation.cpp
)
target_link_libraries(clampsim_clamp PUBLIC clampsim_common Eigen3::Eigen PRIVATE fcl)

clampsim_add_test(clamp_obb_distance_test SOURCES test/obb_distance_test.cpp
                  LIBS clampsim_clamp fcl)
