# Triangle meshes: loading (assimp), STL output, closed primitives, watertightness checks and
# the generated Franka Panda link meshes in robots/panda/meshes/.
add_library(clampsim_geometry STATIC
  mesh.cpp
  panda_meshes.cpp
)
target_link_libraries(clampsim_geometry PUBLIC clampsim_common assimp::assimp Eigen3::Eigen)

clampsim_add_test(geometry_mesh_test SOURCES test/mesh_test.cpp LIBS clampsim_geometry)
