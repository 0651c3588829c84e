find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(PkgConfig REQUIRED)
# Bullet in double precision only: find_package(Bullet) finds the float build, and mixing the
# two corrupts memory silently.
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)

# Robot models, kinematics, geometry, collision and ray casts: no dependency on fusion/.
contactfusion_library(contactfusion_scene scene
  src/geometry.cpp
  src/mesh_loader.cpp
  src/robot_model.cpp
  src/urdf_loader.cpp
  src/kinematics.cpp
  src/robot_config.cpp
  src/collision_world.cpp
  src/ray_caster.cpp
  src/object_config.cpp
  src/scene_mirror.cpp
  src/png_writer.cpp
  src/scene_renderer.cpp
  src/sphere_model.cpp
  src/surface_samples.cpp
  src/object_sdf.cpp
  src/pose_refiner.cpp)
target_include_directories(contactfusion_scene SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(contactfusion_scene
  PUBLIC contactfusion_common Eigen3::Eigen fcl PkgConfig::BULLET64
  PRIVATE ${urdfdom_LIBRARIES} assimp::assimp ZLIB::ZLIB)

# The physical stand-in for a real robot (ground truth, IK): only the validation and the
# simulated robot link it.
add_subdirectory(sim)
