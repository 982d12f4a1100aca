#include "core/texture/procedural.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/image/text.hpp"

namespace splat {

namespace {

constexpr int kMaxTextureSide = 16384;  // 16384^2 RGBA floats = 4 GiB: the memory budget

struct Size {
  int width, height;
};

Size texture_size(const Params& p) {
  std::vector<double> s = p.numbers("size", 2);
  for (double d : s)
    if (d < 1 || d > kMaxTextureSide || d != std::floor(d))
      usage_error(p.where(), "texture size must be whole numbers in [1, {}], got {}x{}", kMaxTextureSide,
                  s[0], s[1]);
  return {static_cast<int>(s[0]), static_cast<int>(s[1])};
}

Rgba color(const Params& p, const std::string& key) {
  std::vector<double> c = p.numbers(key, 3);
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1.0f};
}

ParamInfo size_param(int w, int h) {
  return {"size", Json::array({w, h}), "texture size [width, height] in texels"};
}

// A procedural texture given by a function of the texel center.
template <class F>
class FunctionTexture : public Procedural {
 public:
  FunctionTexture(std::string description, Size size, F f)
      : m_description(std::move(description)), m_size(size), m_f(std::move(f)) {}
  Image generate() const override {
    Image img(m_size.width, m_size.height);
    for (int j = 0; j < m_size.height; ++j)
      for (int i = 0; i < m_size.width; ++i) img.at(i, j) = m_f(i + 0.5, j + 0.5);
    return img;
  }
  std::string to_string() const override { return m_description; }

 private:
  std::string m_description;
  Size m_size;
  F m_f;
};

template <class F>
std::unique_ptr<Procedural> function_texture(std::string description, Size size, F f) {
  return std::make_unique<FunctionTexture<F>>(std::move(description), size, std::move(f));
}

class TextTexture : public Procedural {
 public:
  TextTexture(Size size, std::string text, double font_size, Rgba ink, Rgba paper)
      : m_size(size), m_text(std::move(text)), m_font_size(font_size), m_ink(ink), m_paper(paper) {}

  Image generate() const override {
    const Font font("DejaVuSans");
    std::vector<float> px(static_cast<size_t>(m_size.width) * m_size.height * 3);
    for (size_t i = 0; i < px.size(); i += 3) px[i] = m_paper.r, px[i + 1] = m_paper.g, px[i + 2] = m_paper.b;
    const float ink[3] = {m_ink.r, m_ink.g, m_ink.b};
    // Auto size: the text spans about 90% of the width.
    int font_size = static_cast<int>(m_font_size);
    if (font_size <= 0) {
      const TextBox probe = font.measure(m_text, 100);
      if (probe.empty()) input_error("text texture", "cannot render text: DejaVuSans has no glyphs for it");
      font_size = std::max(4, static_cast<int>(100.0 * 0.9 * m_size.width / probe.width()));
    }
    // Lines repeated down the texture, 1.6 line heights apart, centered horizontally.
    const int line = std::max(1, static_cast<int>(1.6 * font_size));
    const int lines = std::max(1, m_size.height / line);
    const int top = (m_size.height - lines * line) / 2 + line / 2;
    const TextCanvas canvas{px.data(), m_size.width, m_size.height, 3};
    for (int k = 0; k < lines; ++k)
      font.draw(canvas, m_size.width / 2, top + k * line, m_text, font_size, ink, TextAlign::center);
    Image img(m_size.width, m_size.height);
    for (size_t i = 0; i < img.pixel_count(); ++i)
      img.data()[i] = {px[3 * i], px[3 * i + 1], px[3 * i + 2], 1.0f};
    return img;
  }
  std::string to_string() const override { return "text:" + m_text; }

 private:
  Size m_size;
  std::string m_text;
  double m_font_size;
  Rgba m_ink, m_paper;
};

std::vector<RegistryEntry<Procedural>> entries() {
  std::vector<RegistryEntry<Procedural>> e;
  e.push_back({"checker",
               "a checkerboard",
               {size_param(512, 512),
                {"checks", 8, "squares along each axis"},
                {"a", Json::array({1, 1, 1}), "color of the first square (linear RGB)"},
                {"b", Json::array({0, 0, 0}), "color of the second square (linear RGB)"}},
               [](const Params& p) {
                 const Size size = texture_size(p);
                 const int checks = p.integer_in("checks", 1, 1 << 20);
                 const Rgba a = color(p, "a"), b = color(p, "b");
                 return function_texture("checker", size, [=](double s, double t) {
                   int i = static_cast<int>(std::floor(s * checks / size.width));
                   int j = static_cast<int>(std::floor(t * checks / size.height));
                   return ((i + j) & 1) ? b : a;
                 });
               }});
  e.push_back({"zoneplate",
               "0.5 + 0.5 cos(pi r^2 / width): every frequency up to Nyquist",
               {size_param(512, 512)},
               [](const Params& p) {
                 const Size size = texture_size(p);
                 return function_texture("zoneplate", size, [=](double s, double t) {
                   const double ds = s - 0.5 * size.width, dt = t - 0.5 * size.height;
                   const float v =
                       static_cast<float>(0.5 + 0.5 * std::cos(M_PI * (ds * ds + dt * dt) / size.width));
                   return Rgba{v, v, v, 1};
                 });
               }});
  e.push_back({"grating",
               "a sinusoidal grating: mean + amplitude cos(2 pi frequency d.u + phase)",
               {size_param(512, 512),
                {"frequency", 0.1, "cycles per texel"},
                {"angle", 0.0, "direction of d in degrees from the s axis"},
                {"amplitude", 0.5, "amplitude"},
                {"mean", 0.5, "mean value"},
                {"phase", 0.0, "phase in radians"}},
               [](const Params& p) {
                 const Size size = texture_size(p);
                 const double f = p.number_in("frequency", 0, 0.5), a = p.number("amplitude"),
                              m = p.number("mean");
                 const double angle = p.number("angle") * M_PI / 180, phase = p.number("phase");
                 const double ds = std::cos(angle), dt = std::sin(angle);
                 return function_texture("grating", size, [=](double s, double t) {
                   const float v =
                       static_cast<float>(m + a * std::cos(2 * M_PI * f * (ds * s + dt * t) + phase));
                   return Rgba{v, v, v, 1};
                 });
               }});
  e.push_back({"text",
               "lines of text in DejaVuSans, dark on light (the paper's Fig. 2 texture)",
               {size_param(1024, 1024),
                {"text", "Pacific Graphics 2002", "the text"},
                {"font_size", 0.0, "font size in texels (0: the text spans 90% of the width)"},
                {"color", Json::array({0, 0, 0}), "ink color (linear RGB)"},
                {"background", Json::array({1, 1, 1}), "paper color (linear RGB)"}},
               [](const Params& p) -> std::unique_ptr<Procedural> {
                 std::string text = p.text("text");
                 if (text.empty()) usage_error(p.where(), "'text' of 'text' is empty");
                 return std::make_unique<TextTexture>(texture_size(p), text, p.number_in("font_size", 0, 1e5),
                                                      color(p, "color"), color(p, "background"));
               }});
  e.push_back({"constant",
               "one color everywhere",
               {size_param(64, 64), {"color", Json::array({0.5, 0.5, 0.5}), "the color (linear RGB)"}},
               [](const Params& p) {
                 const Rgba c = color(p, "color");
                 return function_texture("constant", texture_size(p), [=](double, double) { return c; });
               }});
  return e;
}

}  // namespace

const Registry<Procedural>& procedural_registry() {
  static const Registry<Procedural> registry("procedural texture", entries());
  return registry;
}

Image make_procedural(const std::string& spec, const std::string& where) {
  return procedural_registry().create(spec, where)->generate();
}

}  // namespace splat
