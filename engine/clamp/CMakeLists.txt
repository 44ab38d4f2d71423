# OBB geometry for clamping identification: the separating-axis overlap test, the SAT distance
# approximation (thesis Alg. 3), exact references (FCL GJK, corner enumeration), the thesis'
# random-pair evaluation, and OBB trees (surface sampling, normal codebook, OBB fitting, the
# tree build and its disk cache). Independent of Simbody.
add_library(clampsim_clamp STATIC
  obb.cpp
  obb_distance.cpp
  obb_fcl.cpp
  obb_evaluation.cpp
  surface_sampling.cpp
  normal_codebook.cpp
  obb_fit.cpp
  obb_tree.cpp
  obb_tree_cache.cpp
  mesh_simplification.cpp
)
target_link_libraries(clampsim_clamp PUBLIC clampsim_common clampsim_geometry Eigen3::Eigen
                      PRIVATE fcl)

clampsim_add_test(clamp_obb_distance_test SOURCES test/obb_distance_test.cpp
                  LIBS clampsim_clamp fcl)
clampsim_add_test(clamp_obb_tree_test SOURCES test/obb_tree_test.cpp LIBS clampsim_clamp)
