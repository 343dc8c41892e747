# coalesce::sim: the engine-neutral world interface, the Box2D backend, robot
# drives, sensor models, the off-screen renderer and the recorder.
add_library(coalesce_sim STATIC
  json.cc
  validate.cc
  overlap.cc
  box2d_world.cc
  json_value.cc
  image.cc
  render.cc
  draw_list.cc
  label_layout.cc
  text.cc
  video.cc
  recorder.cc
  render_bench.cc
  rng.cc
  spatial_index.cc
  line_of_sight.cc
  sensor_readings.cc
  sensors.cc
  sensor_scene.cc
  sensor_bench.cc
)
# FreeType renders the snapshots' text (Debian: libfreetype-dev; the face is
# fonts-dejavu-core's DejaVu Sans).
find_package(Freetype REQUIRED)
target_link_libraries(coalesce_sim PUBLIC box2d::box2d Eigen3::Eigen PkgConfig::OSMESA PNG::PNG ZLIB::ZLIB
                      Freetype::Freetype)
