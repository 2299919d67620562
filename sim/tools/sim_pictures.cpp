// Renders one frame of a scenario as the documentation pictures: the RGB image and a
// colour-mapped depth image (turbo colour map, black = no return). The RGB picture is rendered
// without pixel noise so the PNG stays small enough to commit (< 300 KB); the depth picture
// keeps the full Kinect noise model.
// Usage: lintel_sim_pictures SCENARIO.yaml FRAME OUT_RGB.png OUT_DEPTH.png [SEED]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim/dataset_writer.hpp"
#include "sim/error.hpp"
#include "sim/scenario.hpp"

int main(int argc, char** argv) {
  using namespace lintel::sim;
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml FRAME OUT_RGB.png OUT_DEPTH.png [SEED]\n",
                 argv[0]);
    return 2;
  }
  try {
    const Scenario s = load_scenario(argv[1]);
    const int frame = std::atoi(argv[2]);
    const std::uint64_t seed = argc > 5 ? std::strtoull(argv[5], nullptr, 10) : 1;
    if (!s.depth || !s.color)
      throw SimError(std::string(argv[1]) + ": needs a depth and a color sensor");
    Scene scene;
    build_scene(s.scene, scene);
    const World world(scene, frame / s.rate_hz);
    const Eigen::Isometry3d base = base_pose(s.trajectory, frame, s.frames);
    CameraSpec clean = *s.color;
    clean.noise = false;
    write_color_png(argv[3], render_color(world, clean, {base * s.color->mount.T_base_sensor()},
                                          seed, frame, 3));
    write_depth_preview_png(
        argv[4], render_depth(world, *s.depth, base * s.depth->mount.T_base_sensor(), seed, frame),
        s.depth->max_range);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
