#include <doctest/doctest.h>

#include "core/base/suggest.hpp"

#include "core/base/error.hpp"
#include "core/base/params.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/texture/procedural.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("SPEC strings parse into a name and JSON values, brackets and quotes kept whole") {
  Spec s = Spec::parse("text:text=\"a, b\",size=[64,32],font_size=12", "here");
  CHECK(s.name == "text");
  CHECK(s.values.at("text") == "a, b");
  CHECK(s.values.at("size") == Json::array({64, 32}));
  CHECK(s.values.at("font_size") == 12);
  CHECK(Spec::parse("jsinc", "x").values.empty());
  CHECK(Spec::parse("jsinc:", "x").values.empty());
}

TEST_CASE("bad SPEC strings are usage errors that name the place and list the valid choices") {
  auto message = [](const std::string& spec) -> std::string {
    try {
      make_filter(spec, "--filter");
    } catch (const UsageError& e) {
      return e.what();
    }
    return "no error";
  };
  // The valid names are the registry's, in its order: the kernel list's first, then the others.
  std::string names;
  for (const auto& e : filter_registry().entries()) names += (names.empty() ? "" : ", ") + e.name;
  CHECK(names.rfind("jsinc, jsinc-aniso, jinc, ewa, ", 0) == 0);
  CHECK(names.find(", trilinear, oiio, supersample") != std::string::npos);
  CHECK(message("jsincc") ==
        "--filter: unknown filter 'jsincc', did you mean 'jsinc'? (valid: " + names + ")");
  CHECK(message("lanczos") == "--filter: unknown filter 'lanczos' (valid: " + names + ")");  // nothing near
  CHECK(message("jsinc:raduis=3") ==
        "--filter: unknown parameter 'raduis' for 'jsinc', did you mean 'radius'? (valid: radius, window, "
        "beta, "
        "footprint, "
        "max_footprint)");
  CHECK(message("jsinc:radius=0") == "--filter: 'radius' of 'jsinc' = 0 is out of range [0.5, 16]");
  CHECK(message("jsinc:radius=abc") == "--filter: 'radius' of 'jsinc' must be a number, got \"abc\"");
  CHECK(message("jsinc:window=gauss") ==
        "--filter: 'window' of 'jsinc' = 'gauss' is not one of: lanczos, hann, kaiser, none");
  CHECK(message("jsinc:radius") == "--filter: 'radius' in 'jsinc:radius' is not key=value");
  CHECK(message("supersample:n=2.5") == "--filter: 'n' of 'supersample' must be a whole number, got 2.5");
  CHECK(message("jsinc:radius=2,radius=3") == "--filter: 'radius' given twice in 'jsinc:radius=2,radius=3'");
  CHECK(message("jsinc:radius=2") == "no error");
}

TEST_CASE("procedural textures are built through their registry with checked parameters") {
  Image c = make_procedural("checker:size=[8,4],checks=2", "t");
  CHECK(c.width() == 8);
  CHECK(c.height() == 4);
  CHECK(c.at(0, 0).r == 1.0f);
  CHECK(c.at(4, 0).r == 0.0f);
  CHECK(c.at(4, 2).r == 1.0f);
  CHECK_THROWS_AS(make_procedural("checker:size=[0,4]", "t"), UsageError);
  CHECK_THROWS_AS(make_procedural("grating:frequency=0.7", "t"), UsageError);
  Image g = make_procedural("grating:size=[16,1],frequency=0.25,amplitude=0.5,mean=0.5", "t");
  // Texel centers at 0.5, 1.5, ...: cos(2 pi 0.25 (i + 0.5)) = cos(pi/4 + i pi/2).
  CHECK(g.at(0, 0).r == doctest::Approx(0.5 + 0.5 * std::cos(M_PI / 4)).epsilon(1e-6));
  CHECK(g.at(1, 0).r == doctest::Approx(0.5 + 0.5 * std::cos(3 * M_PI / 4)).epsilon(1e-6));
}

TEST_CASE("the text texture renders DejaVuSans: dark ink covers part of the light paper") {
  Image t = make_procedural("text:size=[256,64],text=PG2002", "t");
  double ink = 0;
  for (size_t i = 0; i < t.pixel_count(); ++i) ink += 1.0 - t.data()[i].r;
  const double covered = ink / t.pixel_count();
  CHECK(covered > 0.05);  // text is there
  CHECK(covered < 0.6);   // and it is text, not a filled page
}

TEST_CASE("did_you_mean: the one or two nearest choices within a third of the word's length in edits") {
  CHECK(edit_distance("raduis", "radius") == 1);  // a transposition is one edit
  CHECK(edit_distance("Render", "render") == 0);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(did_you_mean("rendr", {"render", "warp", "reference"}) == ", did you mean 'render'?");
  CHECK(did_you_mean("--filtr", {"--filter", "--filters"}) == ", did you mean '--filter'?");
  CHECK(did_you_mean("xyz", {"render", "warp"}).empty());                     // nothing near
  CHECK(did_you_mean("ab", {"ac", "ad"}) == ", did you mean 'ac' or 'ad'?");  // two as near: both
  CHECK(did_you_mean("ab", {"ac", "ad", "ae"}).empty());                      // three: no guess
  CHECK(did_you_mean("render", {"render", "renders"}).empty());               // the word itself is known
}

TEST_SUITE_END();
