#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/gnuplot.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {
report::Figure small_figure() {
  report::Figure f;
  f.title = "test \"quoted\"";
  report::Panel p{"τ", "γ̇ (1/s)", "τ (Pa)", false, {}};
  p.series.push_back({"10 %", {1, 2, 3}, {10, 20, 30}, {1, 2, 3}, "linespoints"});
  p.series.push_back({"18 %", {1, 2}, {15, 25}, {}, "lines"});
  f.panels.push_back(p);
  return f;
}
}  // namespace

TEST_CASE("the gnuplot script holds every data point and escapes titles") {
  const auto script = report::gnuplot_script(small_figure(), "svg", "/tmp/x.svg");
  CHECK_THAT(script, Contains("$p0s0 << EOD\n1 10 1\n2 20 2\n3 30 3\nEOD"));
  CHECK_THAT(script, Contains("$p0s1 << EOD\n1 15\n2 25\nEOD"));
  CHECK_THAT(script, Contains("with yerrorlines"));
  CHECK_THAT(script, Contains("title \"test \\\"quoted\\\"\""));
}

TEST_CASE("draw_figure writes a PNG and an SVG through gnuplot") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "gnuplot";
  std::filesystem::remove_all(dir);
  const auto files = report::draw_figure(small_figure(), dir / "fig.png");
  REQUIRE(std::filesystem::exists(files.png));
  REQUIRE(std::filesystem::exists(files.svg));
  std::ifstream png(files.png, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  CHECK(std::string(magic + 1, 3) == "PNG");
  std::ifstream svg(files.svg);
  std::ostringstream text;
  text << svg.rdbuf();
  CHECK_THAT(text.str(), Contains("<svg"));
  CHECK_THAT(text.str(), Contains("18 %"));
  CHECK_FALSE(std::filesystem::exists(dir / "fig.png.gp"));
}

TEST_CASE("a gnuplot failure is reported with gnuplot's message") {
  setenv("RHEO_GNUPLOT", "false", 1);
  CHECK_THROWS_WITH(report::draw_figure(small_figure(), std::filesystem::path(RHEO_BINARY_DIR) / "test-output/never"),
                    Contains("gnuplot failed drawing"));
  unsetenv("RHEO_GNUPLOT");
}
