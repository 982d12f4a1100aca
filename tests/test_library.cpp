/// splat as a library: the one list of kernels and what is derived from it (the registry's
/// capabilities, the forward dispatch, the messages, the docs' filter table), and the version.

#include <doctest/doctest.h>

#include <regex>
#include <set>

#include "core/filters/kernels.hpp"
#include "helpers.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/splat.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("the registry's forward capability is the kernel list, and only it") {
  size_t forward = 0;
  for (const auto& e : filter_registry().entries()) {
    CAPTURE(e.name);
    const bool in_list = is_kernel_name(e.name);
    CHECK(e.has_tag("forward") == in_list);
    // The forward dispatch finds exactly the list's kernels.
    CHECK(is_splattable(*make_filter(e.name, "test")) == in_list);
    forward += in_list;
  }
  CHECK(forward == std::tuple_size_v<SplatKernels>);
  CHECK(kernel_names_in_words() == "jsinc, jsinc-aniso, jinc, ewa, gaussian, table, tent or box");
}

TEST_CASE("a backward-only filter is refused by forward mapping with the list in words") {
  const auto trilinear = make_filter("trilinear", "test");
  try {
    require_splattable(*trilinear, "trilinear", "--filter");
    FAIL("trilinear was taken as splattable");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) ==
          "--filter: 'trilinear' is backward only; forward mapping splats " + kernel_names_in_words());
  }
  CHECK_NOTHROW(require_splattable(*make_filter("gaussian", "test"), "gaussian", "--filter"));
}

TEST_CASE("splat::version() is the project's version, MAJOR.MINOR.PATCH") {
  CHECK(std::regex_match(std::string(version()), std::regex(R"(\d+\.\d+\.\d+)")));
}

TEST_SUITE_END();
