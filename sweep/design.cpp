#include "sweep/design.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/sha256.hpp"
#include "sweep/space_filling.hpp"

namespace rheo::sweep {
namespace {

constexpr int max_points = 100000;

struct Reader {
  std::string source;

  [[noreturn]] void fail(const toml::node& node, const std::string& key, const std::string& what) const {
    throw InputError(InputLocation{source, node.source().begin.line, key}, what);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(InputLocation{source, 0, key}, what);
  }
  double number(const toml::node& node, const std::string& key) const {
    const auto v = node.value<double>();  // integers are numbers too
    if (!v || node.is_boolean() || !std::isfinite(*v)) fail(node, key, "expected a finite number");
    return *v;
  }
  std::int64_t integer(const toml::node& node, const std::string& key, std::int64_t low, std::int64_t high) const {
    const auto* v = node.as_integer();
    if (v == nullptr || v->get() < low || v->get() > high)
      fail(node, key, fmt::format("expected an integer in [{}, {}]", low, high));
    return v->get();
  }
  std::string text(const toml::node& node, const std::string& key) const {
    const auto v = node.value<std::string>();
    if (!v) fail(node, key, "expected a string");
    return *v;
  }
  const toml::array& array(const toml::node& node, const std::string& key, const std::string& of) const {
    const auto* a = node.as_array();
    if (a == nullptr || a->empty()) fail(node, key, "expected a non-empty array of " + of);
    return *a;
  }
  std::vector<double> positive_numbers(const toml::node& node, const std::string& key, const std::string& of) const {
    std::vector<double> values;
    for (const auto& item : array(node, key, of)) {
      const double v = number(item, key);
      if (!(v > 0)) fail(item, key, fmt::format("expected {} > 0, got {}", of, v));
      values.push_back(v);
    }
    return values;
  }
};

// Option names a design may set in [numerics] beyond the numeric ones of sim::number_options().
void read_numerics(const Reader& r, const toml::table& table, sim::ConfigOverrides& o) {
  for (const auto& [k, node] : table) {
    const std::string name(k.str());
    const std::string key = "numerics." + name;
    if (name == "particles") {
      o.particles = static_cast<int>(r.integer(node, key, 1, 10'000'000));
    } else if (name == "threads") {
      o.threads = static_cast<int>(r.integer(node, key, 1, 256));
    } else if (name == "steady-count") {
      o.steady_count = static_cast<int>(r.integer(node, key, 1, 100'000));
    } else if (name == "force") {
      const auto v = node.value<bool>();
      if (!v || !node.is_boolean()) r.fail(node, key, "expected true or false");
      o.force = *v;
    } else if (name == "kappa") {
      const double v = r.number(node, key);
      if (!(v > 0)) r.fail(node, key, fmt::format("expected a positive stiffness number, got {}", v));
      o.kappa = v;
    } else if (name == "target-se") {
      const double v = r.number(node, key);
      if (!(v > 0 && v < 1))
        r.fail(node, key, fmt::format("expected a relative standard error of tau/sigma in (0, 1), got {}", v));
      o.target_se = v;
    } else if (name == "rolling-model") {
      o.rolling_model = r.text(node, key);
    } else if (name == "spin-up") {
      o.spin_up = r.text(node, key);
    } else if (name == "extra-parts") {
      const auto* a = node.as_array();
      if (a == nullptr) r.fail(node, key, "expected an array of contact part names");
      std::vector<std::string> parts;
      for (const auto& item : *a) parts.push_back(r.text(item, key));
      o.extra_parts = parts;
    } else if (name == "seed") {
      r.fail(node, key, "the DEM seeds of a sweep are [sweep] dem_seeds");
    } else if (name == "normal-stress-Pa") {
      r.fail(node, key, "the normal stresses of a sweep are [sweep] normal_stress_Pa");
    } else if (sim::find_number_option("--" + name) != nullptr) {
      o.numbers["--" + name] = r.number(node, key);
    } else {
      r.fail(node, key,
             "unknown key in [numerics]; expected an option of `rheo simulate` without --, e.g. "
             "particles, kappa, force, strip-length-mm, max-strain");
    }
  }
}

bool before(const toml::node& a, const toml::node& b) {
  const auto& x = a.source().begin;
  const auto& y = b.source().begin;
  return x.line != y.line ? x.line < y.line : x.column < y.column;
}

}  // namespace

std::string_view to_string(DesignKind kind) {
  switch (kind) {
    case DesignKind::sobol:
      return "sobol";
    case DesignKind::lhs:
      return "lhs";
    case DesignKind::points:
      return "points";
  }
  return "?";
}

Design parse_design(const std::string& toml_text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(InputLocation{source_name, e.source().begin.line, ""},
                     std::string("not valid TOML: ") + std::string(e.description()));
  }
  const Reader r{source_name};
  Design d;
  d.source = source_name;
  d.sha256 = sha256_hex(toml_text);

  for (const auto& [k, node] : root) {
    const std::string name(k.str());
    const bool table = node.is_table();
    if (!((table && (name == "sweep" || name == "numerics" || name == "free")) ||
          (name == "point" && node.is_array_of_tables())))
      r.fail(node, name, "unknown entry; expected the tables [sweep], [numerics], [free.NAME] and [[point]]");
  }
  const auto* sweep = root["sweep"].as_table();
  if (sweep == nullptr) r.fail("sweep", "missing the [sweep] table");

  bool has_kind = false, has_points = false;
  const toml::node* points_node = nullptr;
  for (const auto& [k, node] : *sweep) {
    const std::string name(k.str());
    const std::string key = "sweep." + name;
    if (name == "name") {
      d.name = r.text(node, key);
      if (d.name.empty()) r.fail(node, key, "expected a non-empty name");
    } else if (name == "design") {
      const auto kind = r.text(node, key);
      if (kind == "sobol")
        d.kind = DesignKind::sobol;
      else if (kind == "lhs")
        d.kind = DesignKind::lhs;
      else if (kind == "points")
        d.kind = DesignKind::points;
      else
        r.fail(node, key, "expected \"sobol\", \"lhs\" or \"points\", got \"" + kind + "\"");
      has_kind = true;
    } else if (name == "points") {
      d.point_count = static_cast<int>(r.integer(node, key, 1, max_points));
      has_points = true;
      points_node = &node;
    } else if (name == "seed") {
      d.seed = static_cast<std::uint64_t>(r.integer(node, key, 0, std::numeric_limits<std::int64_t>::max()));
    } else if (name == "dem_seeds") {
      std::set<std::int64_t> seen;
      for (const auto& item : r.array(node, key, "non-negative integer seeds")) {
        const auto s = r.integer(item, key, 0, std::numeric_limits<std::int64_t>::max());
        if (!seen.insert(s).second) r.fail(item, key, fmt::format("seed {} is given twice", s));
        d.dem_seeds.push_back(static_cast<std::uint64_t>(s));
      }
    } else if (name == "rates_per_s") {
      d.rates_per_s = r.positive_numbers(node, key, "shear rates in 1/s");
    } else if (name == "normal_stress_Pa") {
      d.normal_stresses_Pa = r.positive_numbers(node, key, "normal stresses in Pa");
    } else {
      r.fail(node, key,
             "unknown key in [sweep]; expected name, design, points, seed, dem_seeds, rates_per_s, "
             "normal_stress_Pa");
    }
  }
  if (d.name.empty()) r.fail("sweep.name", "missing: the sweep's name (stored with every run)");
  if (!has_kind) r.fail("sweep.design", "missing: expected \"sobol\", \"lhs\" or \"points\"");
  if (d.dem_seeds.empty()) r.fail("sweep.dem_seeds", "missing: the DEM seeds run at every point, e.g. [1]");
  if (d.rates_per_s.empty()) r.fail("sweep.rates_per_s", "missing: the shear rates in 1/s, e.g. [5, 20, 60]");
  if (d.normal_stresses_Pa.empty()) r.fail("sweep.normal_stress_Pa", "missing: the normal stresses in Pa, e.g. [8000]");
  if (d.kind == DesignKind::points && has_points)
    r.fail(*points_node, "sweep.points", "a points design has its points as [[point]] rows; leave points out");
  if (d.kind != DesignKind::points && !has_points)
    r.fail("sweep.points", fmt::format("missing: the number of design points, an integer in [1, {}]", max_points));

  if (const auto* numerics = root["numerics"].as_table()) read_numerics(r, *numerics, d.overrides);

  if (const auto* free = root["free"].as_table()) {
    std::vector<std::pair<const toml::node*, FreeParameter>> found;
    for (const auto& [k, node] : *free) {
      const std::string name(k.str());
      const std::string key = "free." + name;
      if (name == "normal-stress-Pa")
        r.fail(node, key, "the normal stresses of a sweep are [sweep] normal_stress_Pa, not a free parameter");
      if (sim::find_number_option("--" + name) == nullptr)
        r.fail(node, key,
               "unknown parameter; expected a numeric option of `rheo simulate` without --, e.g. mu, "
               "mu-rol, damping, restitution");
      if (d.overrides.numbers.count("--" + name) != 0)
        r.fail(node, key, "set in [numerics] too; a parameter is either free or fixed");
      const auto* range = node.as_table();
      if (range == nullptr) r.fail(node, key, "expected a table with low and high");
      FreeParameter p{name, NAN, NAN};
      for (const auto& [rk, value] : *range) {
        const std::string bound(rk.str());
        if (bound == "low")
          p.low = r.number(value, key + ".low");
        else if (bound == "high")
          p.high = r.number(value, key + ".high");
        else
          r.fail(value, key + "." + bound, "unknown key; expected low and high");
      }
      if (std::isnan(p.low)) r.fail(node, key + ".low", "missing: the lower end of the range");
      if (std::isnan(p.high)) r.fail(node, key + ".high", "missing: the upper end of the range");
      if (!(p.high > p.low))
        r.fail(node, key, fmt::format("expected low < high, got low = {} and high = {}", p.low, p.high));
      found.emplace_back(&node, p);
    }
    // The file's order, not the table's (alphabetical): it fixes which Sobol dimension is which.
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return before(*a.first, *b.first); });
    for (auto& f : found) d.free.push_back(f.second);
  }

  const auto* rows = root["point"].as_array();
  if (d.kind != DesignKind::points) {
    if (rows != nullptr) r.fail(*rows, "point", "[[point]] rows belong to design = \"points\"");
    if (d.free.empty()) r.fail("free", "missing: at least one free parameter, e.g. [free.mu] low = 0.1 high = 0.9");
    return d;
  }
  if (rows == nullptr || rows->empty()) r.fail("point", "missing: a points design needs [[point]] rows");
  const bool ranges_given = !d.free.empty();
  for (std::size_t k = 0; k < rows->size(); ++k) {
    const auto& row = *(*rows)[k].as_table();
    const std::string key = fmt::format("point[{}]", k + 1);
    if (!ranges_given && k == 0) {
      // Without [free] tables the first row names the parameters (in its order).
      std::vector<std::pair<const toml::node*, std::string>> names;
      for (const auto& [pk, value] : row) {
        const std::string name(pk.str());
        if (sim::find_number_option("--" + name) == nullptr || name == "normal-stress-Pa")
          r.fail(value, key + "." + name, "unknown parameter; expected a numeric option of `rheo simulate` without --");
        if (d.overrides.numbers.count("--" + name) != 0)
          r.fail(value, key + "." + name, "set in [numerics] too; a parameter is either free or fixed");
        names.emplace_back(&value, name);
      }
      if (names.empty()) r.fail(row, key, "expected the free parameters' values");
      std::sort(names.begin(), names.end(), [](const auto& a, const auto& b) { return before(*a.first, *b.first); });
      for (const auto& n : names) d.free.push_back({n.second, INFINITY, -INFINITY});
    }
    std::vector<double> values;
    for (const auto& p : d.free) {
      const auto* value = row.get(p.name);
      if (value == nullptr) r.fail(row, key + "." + p.name, "missing: every point sets every free parameter");
      const double v = r.number(*value, key + "." + p.name);
      if (ranges_given && !(v >= p.low && v <= p.high))
        r.fail(*value, key + "." + p.name,
               fmt::format("expected a value in [free.{}]'s range [{}, {}], got {}", p.name, p.low, p.high, v));
      values.push_back(v);
    }
    for (const auto& [pk, value] : row) {
      const std::string name(pk.str());
      if (std::none_of(d.free.begin(), d.free.end(), [&](const FreeParameter& p) { return p.name == name; }))
        r.fail(value, key + "." + name, "not a free parameter of this design");
    }
    d.explicit_points.push_back(values);
  }
  if (!ranges_given)
    for (std::size_t j = 0; j < d.free.size(); ++j)
      for (const auto& row : d.explicit_points) {
        d.free[j].low = std::min(d.free[j].low, row[j]);
        d.free[j].high = std::max(d.free[j].high, row[j]);
      }
  d.point_count = static_cast<int>(d.explicit_points.size());
  return d;
}

Design read_design_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(InputLocation{path, 0, ""}, "cannot open the design file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_design(text.str(), path);
}

std::vector<std::vector<double>> design_points(const Design& d) {
  if (d.kind == DesignKind::points) return d.explicit_points;
  const int dimensions = static_cast<int>(d.free.size());
  auto unit = d.kind == DesignKind::sobol ? sobol_points(dimensions, d.point_count, d.seed)
                                          : latin_hypercube(dimensions, d.point_count, d.seed);
  for (auto& row : unit)
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = d.free[j].low + row[j] * (d.free[j].high - d.free[j].low);
  return unit;
}

}  // namespace rheo::sweep
