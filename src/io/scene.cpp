#include "io/scene.hpp"

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "effects/registry.hpp"
#include "io/sphere_files.hpp"
#include "io/toml_reader.hpp"

namespace sphlub {

const std::vector<std::pair<std::string, std::string>>& embedded_scene_list();  // generated

const char* const kDefaultSceneName = "sph_suspension";

std::vector<std::string> embedded_scene_names() {
  std::vector<std::string> names;
  for (const auto& [n, t] : embedded_scene_list()) names.push_back(n);
  return names;
}

std::string embedded_scene(const std::string& name) {
  for (const auto& [n, t] : embedded_scene_list())
    if (n == name) return t;
  return "";
}

Geometry Scene::geometry() const {
  Geometry g;
  g.box.length = box.length;
  g.box.periodic = box.periodic;
  g.walls.enabled = walls.enabled;
  if (walls.enabled) {
    const double gdot = shear_rate_from_star(walls.gdot_star, solvent.eta0);
    g.walls.speed = 0.5 * gdot * box.length.z();
  }
  return g;
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) out.push_back(part);
  return out;
}

// Applies one "key=value" override to the parsed document; returns the canonical key.
std::string apply_override(toml::table& root, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos) {
    throw InputError("--set", ov, "expected key=value (e.g. walls.gdot_star=100)");
  }
  const std::string key = trim(ov.substr(0, eq));
  const std::string value = trim(ov.substr(eq + 1));
  std::vector<std::string> seg = split(key, '.');
  if (seg.size() < 2) {
    throw InputError("--set", key, "expected section.key (e.g. run.strain, lubrication.model)");
  }
  for (const std::string& s : seg)
    if (s.empty()) throw InputError("--set", key, "empty key segment");
  // the value as TOML (number, bool, string, array); bare words become strings
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  toml::node& node = *parsed.get("v");

  toml::table* target = nullptr;
  std::string canonical = key;
  std::size_t first = 0;
  const bool by_effect_type = find_effect(seg[0]) != nullptr;
  if (seg[0] == "effects" || by_effect_type) {
    toml::array* arr = root["effects"].as_array();
    if (!arr) throw InputError("--set", key, "the scene has no [[effects]]");
    const std::string sel = by_effect_type ? seg[0] : seg[1];
    first = by_effect_type ? 1 : 2;
    if (seg.size() <= first) throw InputError("--set", key, "missing the parameter name");
    std::string present;
    for (std::size_t k = 0; k < arr->size(); ++k) {
      toml::table* t = arr->get(k)->as_table();
      if (!t) continue;
      const std::string type = t->get("type") ? t->get("type")->value_or(std::string()) : "";
      present += (present.empty() ? "" : ", ") + type;
      if (sel == type || sel == std::to_string(k)) {
        target = t;
        canonical = "effects[" + std::to_string(k) + "]";
      }
    }
    if (!target) {
      throw InputError(
          "--set", key,
          fmt::format("no effect \"{}\" in the scene; effects present: {}", sel, present));
    }
  } else {
    target = &root;
    canonical.clear();
  }
  for (std::size_t k = first; k + 1 < seg.size(); ++k) {
    toml::node* child = target->get(seg[k]);
    if (!child) {
      target->insert(seg[k], toml::table{});
      child = target->get(seg[k]);
    }
    if (!child->as_table()) throw InputError("--set", key, "'" + seg[k] + "' is not a table");
    target = child->as_table();
    canonical += (canonical.empty() ? "" : ".") + seg[k];
  }
  target->insert_or_assign(seg.back(), std::move(node));
  canonical += (canonical.empty() ? "" : ".") + seg.back();
  return canonical;
}

const toml::table* sub_table(const toml::table& root, const char* key, const std::string& file) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  if (!n->as_table()) {
    throw InputError(file, key,
                     fmt::format("expected a table [{}], got {}", key, toml_type_name(*n)));
  }
  return n->as_table();
}

// The SPH fluid's own consistency rules (physics.md 2.4): a whole number of lattice spacings in
// every box length, and (until spheres in the fluid exist) a fluid without spheres or effects.
void check_fluid_scene(const Scene& sc, const std::string& file) {
  const FluidSceneParams& f = sc.fluid;
  const bool spheres = sc.spheres.source != "none";
  if (!spheres && !sc.effects.empty()) {
    throw InputError(file, "effects", "effects act on spheres; a fluid-only scene lists none");
  }
  if (!spheres && sc.solvent.rheology != "newtonian") {
    throw InputError(file, "solvent.rheology",
                     "the SPH solvent is Newtonian (viscosity eta0); a thinning law acts in "
                     "lubrication gaps between spheres only: use \"newtonian\"");
  }
  for (std::size_t k = 0; k < sc.effects.size(); ++k) {
    if (sc.effects[k]->type() != "lubrication") continue;
    for (const ParamInfo& p : sc.effects[k]->parameters())
      if (p.key == "form" && p.value != "\"correction\"" && p.value != "correction")
        throw InputError(file, "effects[" + std::to_string(k) + "].form",
                         "with the SPH fluid the lubrication is a correction for the gaps SPH "
                         "cannot resolve (physics.md 3.2): set form = \"correction\"");
  }
  for (int k = 0; k < 3; ++k) {
    const double cells = sc.box.length[k] / f.dx;
    if (std::abs(cells - std::round(cells)) > 1e-9 * cells || std::round(cells) < 1.0) {
      throw InputError(file, "box.length",
                       fmt::format("L_{} = {:.9g} a is not a whole number of fluid.dx = {:.9g} a "
                                   "({:.6g} spacings): the lattice must fill the box",
                                   "xyz"[k], sc.box.length[k], f.dx, cells));
    }
  }
  if (f.reynolds > 0.0 && !(sc.walls.enabled && sc.walls.gdot_star > 0.0)) {
    throw InputError(file, "fluid.reynolds",
                     "Re_p = rho gdot a^2 / eta0 sets the density from the applied shear rate: it "
                     "needs walls.enabled = true and walls.gdot_star > 0 (or set fluid.density)");
  }
  if (f.initial == "taylor_green" && sc.walls.enabled) {
    throw InputError(file, "fluid.initial", "taylor_green needs a fully periodic box (no walls)");
  }
  if (f.initial == "taylor_green" &&
      std::abs(sc.box.length.x() - sc.box.length.y()) > 1e-12 * sc.box.length.x()) {
    throw InputError(file, "box.length", "taylor_green needs L_x = L_y (k = 2 pi / L_x)");
  }
}

Scene read_scene(const toml::table& root, const std::string& file) {
  Scene sc;
  static const std::set<std::string> top = {"title",    "box",   "walls",   "spheres",
                                            "solvent",  "fluid", "effects", "integrator",
                                            "neighbor", "run",   "output"};
  for (const auto& [k, v] : root) {
    if (!top.count(std::string(k.str()))) {
      throw InputError(file, std::string(k.str()),
                       "unknown section; allowed: box, walls, spheres, solvent, fluid, effects, "
                       "integrator, neighbor, run, output, title");
    }
  }
  if (const toml::node* t = root.get("title")) {
    if (!t->as_string()) throw InputError(file, "title", "expected a string");
    sc.title = t->as_string()->get();
  }
  read_params(sub_table(root, "box", file), file, "box.", sc.box);
  read_params(sub_table(root, "walls", file), file, "walls.", sc.walls);
  read_params(sub_table(root, "spheres", file), file, "spheres.", sc.spheres);
  read_params(sub_table(root, "solvent", file), file, "solvent.", sc.solvent);
  read_params(sub_table(root, "fluid", file), file, "fluid.", sc.fluid);
  read_params(sub_table(root, "integrator", file), file, "integrator.", sc.integrator);
  read_params(sub_table(root, "neighbor", file), file, "neighbor.", sc.neighbor);
  read_params(sub_table(root, "run", file), file, "run.", sc.run);
  read_params(sub_table(root, "output", file), file, "output.", sc.output);

  const SolventRheology rheology(sc.solvent);
  if (const toml::node* e = root.get("effects")) {
    const toml::array* arr = e->as_array();
    if (!arr) throw InputError(file, "effects", "expected an array of tables [[effects]]");
    std::set<std::string> seen;
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const std::string prefix = "effects[" + std::to_string(k) + "].";
      const toml::table* t = arr->get(k)->as_table();
      if (!t) throw InputError(file, "effects[" + std::to_string(k) + "]", "expected a table");
      std::string allowed;
      for (const EffectEntry& en : effect_registry())
        allowed += std::string(allowed.empty() ? "" : ", ") + "\"" + en.type + "\"";
      const toml::node* type = t->get("type");
      if (!type || !type->as_string()) {
        throw InputError(file, prefix + "type", "every effect needs type = one of " + allowed);
      }
      const std::string name = type->as_string()->get();
      const EffectEntry* entry = find_effect(name);
      if (!entry)
        throw InputError(file, prefix + "type",
                         "unknown effect \"" + name + "\"; allowed " + allowed);
      if (!seen.insert(name).second)
        throw InputError(file, prefix + "type", "effect \"" + name + "\" listed twice");
      TomlReader reader(t, file, prefix);
      reader.skip("type");
      sc.effects.push_back(entry->make(reader, rheology));
      reader.finish();
    }
  }

  // consistency between sections
  const auto& per = sc.box.periodic;
  if (sc.walls.enabled && per[2]) {
    throw InputError(file, "box.periodic",
                     "walls need z bounded: set box.periodic = [true, true, false] (walls with a "
                     "fully periodic box are not allowed)");
  }
  if (!per[0] || !per[1]) {
    throw InputError(file, "box.periodic",
                     "x and y must be periodic: allowed [true, true, true] "
                     "or [true, true, false] with walls");
  }
  if (!sc.walls.enabled && !per[2]) {
    throw InputError(file, "box.periodic",
                     "a bounded z needs walls: set walls.enabled = true or "
                     "make z periodic");
  }
  if (sc.spheres.source == "packing" && sc.spheres.velocities == "file") {
    throw InputError(file, "spheres.velocities", "\"file\" needs source = \"csv\" or \"lammps\"");
  }
  if (sc.spheres.source != "packing" && sc.spheres.source != "none" && sc.spheres.file.empty()) {
    throw InputError(file, "spheres.file", "source = \"" + sc.spheres.source + "\" needs a file");
  }
  const bool has_length = sc.run.steps > 0 || sc.run.time > 0.0;
  if (sc.walls.enabled && sc.walls.gdot_star == 0.0 && !has_length) {
    throw InputError(file, "run.steps",
                     "without shear (walls.gdot_star = 0) give run.steps or run.time");
  }
  if (!sc.walls.enabled && !has_length) {
    throw InputError(file, "run.steps",
                     "without walls there is no applied strain: give run.steps or run.time");
  }
  if (sc.walls.enabled && sc.walls.gdot_star > 0.0 && sc.spheres.source != "none" &&
      sc.run.steps == 0) {
    const double strain =
        sc.run.time > 0.0 ? shear_rate_from_star(sc.walls.gdot_star, sc.solvent.eta0) * sc.run.time
                          : sc.run.strain;
    if (sc.run.transient_strain >= strain)
      throw InputError(file, "run.transient_strain",
                       fmt::format("{:g} is not below the run's strain {:g}: no sample would be "
                                   "averaged after the transient; lower it or lengthen the run",
                                   sc.run.transient_strain, strain));
  }
  if (sc.fluid.enabled) {
    check_fluid_scene(sc, file);
  } else {
    if (sc.spheres.motion != "free") {
      throw InputError(file, "spheres.motion", "\"prescribed\" needs the SPH fluid");
    }
    if (sc.spheres.source == "none") {
      throw InputError(file, "spheres.source",
                       "\"none\" leaves nothing to simulate without the SPH fluid (set "
                       "fluid.enabled = true, or choose packing, csv or lammps)");
    }
    if (sc.integrator.dt == 0.0 && !(sc.walls.enabled && sc.walls.gdot_star > 0.0)) {
      throw InputError(file, "integrator.dt",
                       "without shear the time step cannot be derived: give dt > 0");
    }
  }
  // keys the scene's mode does not use are refused rather than silently ignored
  if (sc.fluid.enabled) {
    if (const toml::table* t = sub_table(root, "spheres", file)) {
      for (const char* k : {"stokes", "density"})
        if (t->contains(k))
          throw InputError(file, std::string("spheres.") + k,
                           "has no effect with the SPH fluid: the spheres are neutrally buoyant, "
                           "their density is the fluid's (fluid.density, or set by "
                           "fluid.reynolds); remove the key");
    }
  } else if (const toml::table* t = sub_table(root, "fluid", file)) {
    for (const auto& [k, v] : *t)
      if (k.str() != "enabled")
        throw InputError(file, "fluid." + std::string(k.str()),
                         "has no effect without the SPH fluid (fluid.enabled = false: lubrication "
                         "dynamics); remove the key or set fluid.enabled = true");
  }
  return sc;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name, const std::string& directory,
                  const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name, "",
                     fmt::format("TOML syntax error at line {}, column {}: {}",
                                 e.source().begin.line, e.source().begin.column, e.description()));
  }
  if (root.empty() && overrides.empty())
    throw InputError(name, "",
                     "the scene is empty (no sections or keys): a scene needs at least [box], "
                     "[spheres] and [run]; `sphlub scenes` lists examples to start from");
  std::set<std::string> set_keys;
  for (const std::string& ov : overrides) set_keys.insert(apply_override(root, ov));
  Scene sc;
  try {
    sc = read_scene(root, name);
  } catch (const InputError& e) {
    // an error at a key an override set, or on the path to one (`--set spheres.foo.bar=1`
    // fails at spheres.foo), is the override's
    for (const std::string& k : set_keys)
      if (k == e.key() || k.rfind(e.key() + ".", 0) == 0)
        throw InputError("--set", e.key(), e.detail());
    throw;
  }
  sc.name = name;
  sc.directory = directory;
  std::ostringstream os;
  os << root;
  sc.source_text = os.str();
  return sc;
}

Scene load_scene(const std::string& spec, const std::vector<std::string>& overrides) {
  const std::string name = spec.empty() ? kDefaultSceneName : spec;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!spec.empty() && fs::exists(spec, ec)) {
    std::ifstream in(spec);
    if (!in) throw InputError(spec, "", "cannot read the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(spec, "", "error while reading the scene file");
    return parse_scene(ss.str(), spec, fs::path(spec).parent_path().string(), overrides);
  }
  const std::string text = embedded_scene(name);
  if (text.empty()) {
    std::string names;
    for (const std::string& n : embedded_scene_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(spec, "",
                     "no such scene file, and not an embedded scene (embedded: " + names + ")");
  }
  return parse_scene(text, name, "", overrides);
}

}  // namespace sphlub
