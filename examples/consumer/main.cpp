// Loads a scene, renders it by both mappings with splat's own filters, writes the forward render
// and prints how far it is from the backward one and how much weight leaked.
//   consumer SCENE.json OUT.png
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <splat/splat.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer SCENE.json OUT.png\n");
    return 2;
  }
  try {
    const splat::Scene scene = splat::load_scene(argv[1], {"camera.width=256", "camera.height=256"});
    splat::SceneRenderOptions options;
    options.quiet = true;
    const splat::SceneRender backward = splat::render_scene(scene, splat::Mapping::backward, options);
    const splat::SceneRender forward = splat::render_scene(scene, splat::Mapping::forward, options);
    splat::write_image(argv[2], forward.color, {});
    double leaked = 0;
    for (float w : forward.weight) leaked += w > 0 ? std::abs(1.0 - w) : 0.0;
    std::printf("splat %s: %s, forward vs backward %.2f dB PSNR, mean |1 - weight| %.4f\n",
                std::string(splat::version()).c_str(), argv[2], splat::psnr(forward.color, backward.color),
                leaked / static_cast<double>(forward.weight.size()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
