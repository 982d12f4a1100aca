/// `splat texture SPEC -o OUT`: writes a procedural texture (checker, zoneplate, grating, text,
/// constant) to an image file, e.g. as the input of a warp.

#include <iostream>

#include "core/image/image_io.hpp"
#include "core/texture/procedural.hpp"
#include "splat/app/commands.hpp"

namespace splat {

namespace {

struct TextureOptions {
  std::string spec, output, colorspace = "auto";
  bool list = false;
};

int run_texture(const TextureOptions& o) {
  if (o.list) {
    std::cout << procedural_registry().describe();
    return 0;
  }
  if (o.spec.empty() || o.output.empty()) usage_error("texture", "give a SPEC and -o OUT (or --list)");
  const ColorSpace colorspace = parse_colorspace(o.colorspace, "--colorspace");
  Image image = make_procedural(o.spec, "texture SPEC");
  WriteOptions wo;
  wo.channels = 3;
  wo.colorspace = colorspace;
  wo.metadata = {{"splat:procedural", o.spec}};
  write_image(o.output, image, wo);
  return 0;
}

}  // namespace

Command add_texture_command(CLI::App& app) {
  auto o = std::make_shared<TextureOptions>();
  CLI::App* sub =
      app.add_subcommand("texture", "write a procedural texture, e.g. 'zoneplate:size=[1024,1024]'");
  sub->add_option("spec", o->spec,
                  "procedural SPEC: checker, zoneplate, grating, text, constant (see --list)");
  sub->add_option("-o,--output", o->output, "output image");
  sub->add_option("--colorspace", o->colorspace, "auto (PNG gets sRGB-encoded values), linear, srgb");
  sub->add_flag("--list", o->list, "list the procedural textures and their parameters");
  return [o] { return run_texture(*o); };
}

const CommandRegistration registered_texture{30, add_texture_command};

}  // namespace splat
