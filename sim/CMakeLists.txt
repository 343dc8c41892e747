# coalesce::sim: the engine-neutral world interface, the Box2D and MuJoCo backends, robot
# drives, sensor models, the off-screen renderer, the recorder, and the world
# files (worlds/*.yaml) with the strict YAML reader they are read with.
add_library(coalesce_sim STATIC
  yaml_file.cc
  world_file.cc
  json.cc
  validate.cc
  overlap.cc
  box2d_world.cc
  mujoco_world.cc
  mujoco_render.cc
  rendered_camera.cc
  world_factory.cc
  json_value.cc
  image.cc
  render.cc
  render_view.cc
  draw_list.cc
  label_layout.cc
  text.cc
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
  sensors_rendered.cc
  sensor_bench.cc
)
# FreeType renders the snapshots' text (Debian: libfreetype-dev; the face is
# fonts-dejavu-core's DejaVu Sans).
find_package(Freetype REQUIRED)
# mujoco::mujoco from Debian's libmujoco-dev (its config wants libqhull-dev's
# headers). Never libEGL: with OSMesa in the same process it breaks GL.
target_link_libraries(coalesce_sim PUBLIC coalesce_options box2d::box2d mujoco::mujoco Eigen3::Eigen
                      PkgConfig::OSMESA PNG::PNG ZLIB::ZLIB Freetype::Freetype)
# The YAML reader converts a subtree or a whole file to allocation::Tree
# (Node::ToTree, Node::ToFileTree), how allocation reads input without a
# parser; yaml-cpp itself stays in the .cc files (no header includes it).
target_link_libraries(coalesce_sim PUBLIC coalesce_allocation PRIVATE yaml-cpp)
add_library(coalesce::sim ALIAS coalesce_sim)
