# coalesce::sim: the engine-neutral world interface, the Box2D and MuJoCo backends, robot
# drives, sensor models, the off-screen renderer and the recorder.
add_library(coalesce_sim STATIC
  json.cc
  validate.cc
  overlap.cc
  box2d_world.cc
  mujoco_world.cc
  world_factory.cc
  json_value.cc
  image.cc
  render.cc
  video.cc
  recorder.cc
  motion.cc
  render_bench.cc
  rng.cc
  spatial_index.cc
  line_of_sight.cc
  sensor_readings.cc
  sensors.cc
  sensor_scene.cc
  sensor_bench.cc
)
# mujoco::mujoco from Debian's libmujoco-dev (its config wants libqhull-dev's
# headers). Never libEGL: with OSMesa in the same process it breaks GL.
target_link_libraries(coalesce_sim PUBLIC coalesce_options box2d::box2d mujoco::mujoco Eigen3::Eigen
                      PkgConfig::OSMESA PNG::PNG ZLIB::ZLIB)
add_library(coalesce::sim ALIAS coalesce_sim)
