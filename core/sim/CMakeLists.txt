# Simulation: robot from URDF (urdfdom + assimp), kinematics (orocos-kdl), Bullet world,
# grasping, pick/place primitives, episode API.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(assimp REQUIRED)
find_package(Bullet REQUIRED)
add_library(ink_sim
  robot_model.cpp
  arm_kinematics.cpp
  sim_world.cpp
  arm_controller.cpp
  pick_place.cpp
  observer.cpp
  environment.cpp
  heightmap_picture.cpp
)
add_library(ink::sim ALIAS ink_sim)
target_include_directories(ink_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ink_sim SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS}
  ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(ink_sim
  PUBLIC ink_planning ink_perception ink_terrain ink_scene ink_util Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} ${orocos_kdl_LIBRARIES} assimp::assimp console_bridge
          ${BULLET_LIBRARIES} nlohmann_json::nlohmann_json)
