#include "config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "contact_time.hpp"
#include "input_error.hpp"
#include "particles_csv.hpp"

namespace shearcell {

const std::vector<KeySpec>& config_schema() {
  static const std::vector<KeySpec> schema = {
      {"scene", 's', "\"couette\"", "-", "scene", "all",
       "which scene: \"couette\" (the paper's shear cell) or \"particles\" (disks from a CSV "
       "file)"},
      {"seed", 'i', "1", "-", "non-negative", "couette",
       "seed of the random placement in the expanded ring"},
      {"disks.n_small", 'i', "2511", "-", "non-negative", "couette",
       "number of small disks (Table II)"},
      {"disks.n_large", 'i', "410", "-", "non-negative", "couette",
       "number of large disks (Table II)"},
      {"disks.small_diameter", 'r', "7.42e-3", "m", "positive", "couette",
       "small disk diameter d (Table I)"},
      {"disks.small_mass", 'r', "0.275e-3", "kg", "positive", "couette",
       "small disk mass (Table I)"},
      {"disks.large_diameter", 'r', "8.99e-3", "m", "positive", "couette",
       "large disk diameter (Table I)"},
      {"disks.large_mass", 'r', "0.490e-3", "kg", "positive", "couette",
       "large disk mass (Table I)"},
      {"walls.wheel_radius", 'r', "0.10049", "m", "positive", "couette",
       "radius R of the wheel, where its wall-disk centres sit (see configs/README.md for why)"},
      {"walls.ring_radius", 'r', "0.2524", "m", "positive", "couette",
       "radius R_o of the outer ring after compression, where its wall-disk centres sit"},
      {"walls.prepare_radius", 'r', "0.34", "m", "positive", "couette",
       "radius of the expanded ring in which the disks are placed (R_prepare > R_o)"},
      {"walls.disk_diameter", 'r', "2.5e-3", "m", "positive", "couette",
       "diameter d_wall of the wall disks (Table I)"},
      {"walls.spacing", 'r', "6.91e-3", "m", "positive", "couette",
       "target arc spacing of wall-disk centres; counts are round(2 pi r / spacing)"},
      {"contact.k_n", 'r', "352.1", "N/m", "positive", "all", "normal spring constant (Table I)"},
      {"contact.gamma_n", 'r', "0.19", "kg/s", "non-negative", "all",
       "normal viscous coefficient (Table I)"},
      {"contact.gamma_t", 'r', "0.15", "kg/s", "non-negative", "all",
       "tangential viscous coefficient (Table I)"},
      {"contact.mu", 'r', "0.44", "-", "non-negative", "all",
       "Coulomb friction coefficient (Table I)"},
      {"contact.clamp_attraction", 'b', "false", "-", "any", "all",
       "true: f_n = max(0, k delta + gamma delta'); false: the linear law as written, "
       "attractive at the end of a damped contact (analytic t_c and e hold)"},
      {"bottom.mu", 'r', "2e-5", "-", "non-negative", "all",
       "bottom friction coefficient mu_b (Table I); 0 turns it off"},
      {"bottom.g", 'r', "9.81", "m/s^2", "positive", "all",
       "gravitational acceleration pressing disks on the plate"},
      {"bottom.v_reg", 'r', "1e-5", "m/s", "positive", "all",
       "below this speed bottom friction falls linearly to zero (continuity at v = 0)"},
      {"time.dt", 'r', "0", "s", "non-negative", "all",
       "time step; 0 chooses t_c,min / time.steps_per_contact"},
      {"time.integrator", 's', "\"verlet\"", "-", "integrator", "all",
       "\"verlet\": velocity Verlet, damping sees the predicted end-of-step velocity (2nd order); "
       "\"verlet_half\": damping sees the half-step velocity, as LAMMPS gran/hooke (1st order); "
       "\"gear5\": 6-value Gear predictor-corrector (serial)"},
      {"time.steps_per_contact", 'r', "50", "-", "positive", "all",
       "steps per shortest contact duration when time.dt = 0"},
      {"neighbours.skin", 'r', "6e-4", "m", "positive", "all",
       "Verlet-list skin; the list is rebuilt when a disk has moved half of it"},
      {"neighbours.wall_skin", 'r', "1.8e-3", "m", "positive", "all",
       "the same for the wall (and fixed) disks, which move rigidly with their wall; a free "
       "disk's pair with one of them is listed within the mean of the two skins"},
      {"compress.omega", 'r', "0.1", "1/s", "non-negative", "couette",
       "wheel rate while the ring is compressed"},
      {"compress.duration", 'r', "2.0", "s", "positive", "couette",
       "time over which the ring shrinks to R_o"},
      {"compress.approach_radius", 'r', "0", "m", "non-negative", "couette",
       "0: none; else the ring first closes from walls.prepare_radius to this radius in "
       "compress.approach_duration (a large cell's dilute start), then to R_o in "
       "compress.duration"},
      {"compress.approach_duration", 'r', "0", "s", "non-negative", "couette",
       "time of the approach to compress.approach_radius"},
      {"shear.omega", 'r', "0.1", "1/s", "non-negative", "couette",
       "wheel rate Omega of the shear phase"},
      {"shear.until", 'r', "360", "s", "positive", "couette",
       "simulated time at which the run ends"},
      {"shear.drive", 's', "\"rate\"", "-", "drive", "couette",
       "\"rate\": the wheel turns at shear.omega whatever the grains do; \"torque_limited\": a "
       "motor of at most shear.max_torque holds it at shear.omega, and beyond that limit the "
       "wheel (moment of inertia shear.wheel_inertia) slows, stalls or sticks and slips"},
      {"shear.max_torque", 'r', "0", "N m", "non-negative", "couette",
       "the torque-limited motor's largest torque (shear.drive = \"torque_limited\")"},
      {"shear.wheel_inertia", 'r', "0", "kg m^2", "non-negative", "couette",
       "the wheel's moment of inertia about its axis (shear.drive = \"torque_limited\")"},
      {"particles.file", 's', "\"\"", "-", "file", "particles",
       "CSV disk list (id,x,y,vx,vy,spin,diameter,mass,fixed), relative to the config file"},
      {"particles.until", 'r', "0.01", "s", "positive", "particles",
       "simulated time at which the run ends"},
      {"output.checkpoint_every", 'r', "10", "s", "non-negative", "all",
       "simulated time between periodic checkpoints; 0: only at phase boundaries, the end and on "
       "signals"},
      {"output.frame_every", 'r', "0.5", "s", "non-negative", "all",
       "simulated time between trajectory frames; 0: no frames"},
      {"output.progress_every", 'r', "5", "s (wall)", "positive", "all",
       "interval of the plain progress lines when not on a terminal"},
      {"watchdog.max_overlap", 'r', "0.1", "d", "non-negative", "all",
       "stop with exit status 3 when an overlap exceeds this fraction of the smallest free "
       "diameter; 0: off"},
      {"watchdog.max_speed", 'r', "10", "m/s", "non-negative", "all",
       "stop with exit status 3 when a disk is faster than this; 0: off"},
      {"watchdog.every", 'i', "100", "steps", "non-negative", "all",
       "steps between watchdog checks; 0: off"},
  };
  return schema;
}

namespace {

const KeySpec* find_key(const std::string& key) {
  for (const KeySpec& k : config_schema())
    if (key == k.key) return &k;
  return nullptr;
}

bool applies(const KeySpec& k, Scene scene) {
  const std::string s = k.scenes;
  return s == "all" || (s == "couette") == (scene == Scene::couette);
}

std::string type_name(char t) {
  switch (t) {
    case 'r':
      return "a number";
    case 'i':
      return "a whole number";
    case 'b':
      return "true or false";
    default:
      return "a string";
  }
}

// Convert a TOML node to the key's type; false on a type mismatch.
bool convert(const toml::node& node, char type, ConfigValue& out) {
  switch (type) {
    case 'r':
      if (auto v = node.as_floating_point()) return out = v->get(), true;
      if (auto v = node.as_integer()) return out = static_cast<double>(v->get()), true;
      return false;
    case 'i':
      if (auto v = node.as_integer()) return out = v->get(), true;
      return false;
    case 'b':
      if (auto v = node.as_boolean()) return out = v->get(), true;
      return false;
    default:
      if (auto v = node.as_string()) return out = v->get(), true;
      return false;
  }
}

ConfigValue parse_default(const KeySpec& k) {
  auto t = toml::parse(std::string("v = ") + k.fallback);
  ConfigValue v;
  convert(*t.get("v"), k.type, v);
  return v;
}

void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [key, node] : t) {
    const std::string full =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table())
      flatten(*sub, full, out);
    else
      out.emplace_back(full, &node);
  }
}

// The shortest text that reads back as the same double.
std::string fmt_double(double v) {
  char buf[64];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string value_text(const ConfigValue& v) {
  if (auto b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (auto i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (auto d = std::get_if<double>(&v)) return fmt_double(*d);
  std::ostringstream os;
  os << toml::value<std::string>(std::get<std::string>(v));
  return os.str();
}

double real(const Config& c, const char* key) {
  return std::get<double>(c.values.at(key));
}
std::int64_t integer(const Config& c, const char* key) {
  return std::get<std::int64_t>(c.values.at(key));
}

// Shortest contact of the pair kinds the scene has (free-free, free-immovable).
PairTiming shortest_contact(const Config& c, const std::vector<double>& free_masses,
                            bool has_immovable) {
  std::vector<double> partners = free_masses;
  if (has_immovable) partners.push_back(std::numeric_limits<double>::infinity());
  PairTiming best{0, std::numeric_limits<double>::infinity(), 0, 0};
  bool any = false;
  for (std::size_t a = 0; a < free_masses.size(); ++a)
    for (std::size_t b = a; b < partners.size(); ++b) {
      const PairTiming t = pair_timing(c.model.contact, free_masses[a], partners[b]);
      if (!any || t.undamped_omega_rad_s > best.undamped_omega_rad_s) best = t, any = true;
    }
  return best;
}

// Every key the file and the overrides give, with where it was given. Bad TOML, an unknown
// key or a value of the wrong type: InputError naming the file, line and key.
using Given = std::map<std::string, std::pair<ConfigValue, std::string>>;  // value, where
Given read_given(const std::string& path, const std::vector<std::string>& overrides) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path + ": cannot read the config file (no such file)");
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }

  std::vector<std::pair<std::string, const toml::node*>> entries;
  flatten(table, "", entries);
  Given given;
  for (const auto& [key, node] : entries) {
    const std::string where = path + ":" + std::to_string(node->source().begin.line);
    const KeySpec* spec = find_key(key);
    if (!spec) throw InputError(where + ": unknown key '" + key + "' (see configs/README.md)");
    ConfigValue v;
    if (!convert(*node, spec->type, v))
      throw InputError(where + ": key '" + key + "' must be " + type_name(spec->type));
    given[key] = {v, where};
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) throw InputError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    const KeySpec* spec = find_key(key);
    if (!spec)
      throw InputError("--set " + o + ": unknown key '" + key + "' (see configs/README.md)");
    ConfigValue v;
    bool ok = false;
    try {
      auto t = toml::parse("v = " + text);
      ok = convert(*t.get("v"), spec->type, v);
    } catch (const toml::parse_error&) {
      if (spec->type == 's') v = text, ok = true;
    }
    if (!ok)
      throw InputError("--set " + o + ": key '" + key + "' must be " + type_name(spec->type));
    given[key] = {v, "--set " + o};
  }

  return given;
}

Scene scene_of(const Given& given, std::string& scene) {
  const auto scene_it = given.find("scene");
  scene = scene_it == given.end() ? "couette" : std::get<std::string>(scene_it->second.first);
  if (scene == "couette")
    return Scene::couette;
  else if (scene == "particles")
    return Scene::particles;
  else
    throw InputError(scene_it->second.second +
                     ": key 'scene' must be \"couette\" or \"particles\", not \"" + scene + "\"");
}

// Each key of the scene, given or by default, checked against its rule, into c.values.
void check_values(Config& c, const Given& given, const std::string& scene) {
  const std::string& path = c.path;
  for (const KeySpec& k : config_schema()) {
    const auto it = given.find(k.key);
    if (it != given.end() && !applies(k, c.scene))
      throw InputError(it->second.second + ": key '" + k.key + "' does not apply to scene '" +
                       scene + "'");
    if (!applies(k, c.scene)) continue;
    const ConfigValue v = it != given.end() ? it->second.first : parse_default(k);
    const std::string where = it != given.end() ? it->second.second : path + " (default)";
    const std::string rule = k.rule;
    if (const double* d = std::get_if<double>(&v)) {
      if (!std::isfinite(*d)) throw InputError(where + ": key '" + k.key + "' must be finite");
      if (rule == "positive" && !(*d > 0.0))
        throw InputError(where + ": key '" + std::string(k.key) + "' must be positive (" + k.unit +
                         "), not " + fmt_double(*d));
      if (rule == "non-negative" && *d < 0.0)
        throw InputError(where + ": key '" + std::string(k.key) + "' must not be negative, not " +
                         fmt_double(*d));
    }
    if (const auto* i = std::get_if<std::int64_t>(&v)) {
      if (rule == "non-negative" && *i < 0)
        throw InputError(where + ": key '" + std::string(k.key) + "' must not be negative");
      if (std::string(k.key).rfind("disks.n_", 0) == 0 && *i > 10'000'000)
        throw InputError(where + ": key '" + std::string(k.key) + "' is larger than 10,000,000");
    }
    c.values[k.key] = v;
  }
}

// The contact law, bottom friction, neighbour list, integrator, output and watchdog keys.
void read_model(Config& c) {
  const std::string& path = c.path;
  ContactLaw& law = c.model.contact;
  law.k_n_N_m = real(c, "contact.k_n");
  law.gamma_n_kg_s = real(c, "contact.gamma_n");
  law.gamma_t_kg_s = real(c, "contact.gamma_t");
  law.mu = real(c, "contact.mu");
  law.clamp_attraction = std::get<bool>(c.values.at("contact.clamp_attraction"));
  c.model.bottom.mu_b = real(c, "bottom.mu");
  c.model.bottom.g_m_s2 = real(c, "bottom.g");
  c.model.bottom.v_reg_m_s = real(c, "bottom.v_reg");
  c.model.skin_m = real(c, "neighbours.skin");
  c.model.wall_skin_m = real(c, "neighbours.wall_skin");
  {
    const std::string integrator = std::get<std::string>(c.values.at("time.integrator"));
    if (integrator == "verlet")
      c.model.integrator = Integrator::verlet;
    else if (integrator == "verlet_half")
      c.model.integrator = Integrator::verlet_half;
    else if (integrator == "gear5")
      c.model.integrator = Integrator::gear5;
    else
      throw InputError(
          path +
          ": key 'time.integrator' must be \"verlet\", \"verlet_half\" or \"gear5\", not \"" +
          integrator + "\"");
  }
  c.dt_per_contact = real(c, "time.steps_per_contact");
  c.progress_every_s = real(c, "output.progress_every");
  c.checkpoint_every_s = real(c, "output.checkpoint_every");
  c.frame_every_s = real(c, "output.frame_every");
  c.watchdog_every = static_cast<std::uint64_t>(integer(c, "watchdog.every"));
  c.watchdog.max_speed_m_s = real(c, "watchdog.max_speed");
}

// The shear phase's wheel drive (wheel_drive.hpp).
void read_drive(Config& c) {
  const std::string drive = std::get<std::string>(c.values.at("shear.drive"));
  WheelDrive& d = c.protocol.shear_drive;
  d.max_torque_Nm = real(c, "shear.max_torque");
  d.inertia_kg_m2 = real(c, "shear.wheel_inertia");
  if (drive == "rate") {
    d.kind = DriveKind::rate;
  } else if (drive == "torque_limited") {
    d.kind = DriveKind::torque_limited;
    if (!(d.max_torque_Nm > 0.0) || !(d.inertia_kg_m2 > 0.0))
      throw InputError(c.path +
                       ": shear.drive = \"torque_limited\" needs keys 'shear.max_torque' and "
                       "'shear.wheel_inertia' both positive");
  } else {
    throw InputError(c.path + ": key 'shear.drive' must be \"rate\" or \"torque_limited\", not \"" +
                     drive + "\"");
  }
}

// The Couette scene's keys, checked against each other; the free disks' masses.
void read_couette(Config& c, double overlap_fraction, std::vector<double>& free_masses,
                  bool& has_immovable) {
  CouetteParams& p = c.couette;
  const std::string& path = c.path;
  p.seed = static_cast<std::uint64_t>(integer(c, "seed"));
  p.n_small = static_cast<std::uint32_t>(integer(c, "disks.n_small"));
  p.n_large = static_cast<std::uint32_t>(integer(c, "disks.n_large"));
  p.small = {real(c, "disks.small_diameter"), real(c, "disks.small_mass")};
  p.large = {real(c, "disks.large_diameter"), real(c, "disks.large_mass")};
  p.wheel_radius_m = real(c, "walls.wheel_radius");
  p.ring_radius_m = real(c, "walls.ring_radius");
  p.prepare_radius_m = real(c, "walls.prepare_radius");
  p.wall_disk_diameter_m = real(c, "walls.disk_diameter");
  p.wall_spacing_m = real(c, "walls.spacing");
  c.protocol.compress_omega_rad_s = real(c, "compress.omega");
  c.protocol.compress_duration_s = real(c, "compress.duration");
  c.protocol.approach_radius_m = real(c, "compress.approach_radius");
  c.protocol.approach_duration_s = real(c, "compress.approach_duration");
  if (c.protocol.approach_radius_m > 0.0 && !(p.ring_radius_m < c.protocol.approach_radius_m &&
                                              c.protocol.approach_radius_m < p.prepare_radius_m))
    throw InputError(path +
                     ": key 'compress.approach_radius' must lie between 'walls.ring_radius' and "
                     "'walls.prepare_radius' (or be 0: no approach)");
  if ((c.protocol.approach_radius_m > 0.0) != (c.protocol.approach_duration_s > 0.0))
    throw InputError(path +
                     ": keys 'compress.approach_radius' and 'compress.approach_duration' go "
                     "together: both positive, or both 0 (no approach)");
  c.protocol.shear_omega_rad_s = real(c, "shear.omega");
  c.protocol.until_s = real(c, "shear.until");
  read_drive(c);
  if (p.n_small + p.n_large == 0)
    throw InputError(path +
                     ": keys 'disks.n_small' and 'disks.n_large' are both 0: no disks to simulate");
  if (!(p.wheel_radius_m < p.ring_radius_m && p.ring_radius_m < p.prepare_radius_m))
    throw InputError(
        path +
        ": keys 'walls.wheel_radius' < 'walls.ring_radius' < 'walls.prepare_radius' must hold");
  // A small disk must not slip through the gaps of the expanded ring.
  const double gap =
      p.wall_spacing_m * p.prepare_radius_m / p.ring_radius_m - p.wall_disk_diameter_m;
  const double smallest = std::min(p.small.diameter_m, p.large.diameter_m);
  if (gap >= smallest)
    throw InputError(
        path + ": key 'walls.prepare_radius': at that radius the gaps between ring disks (" +
        fmt_double(gap) + " m) let disks of " + fmt_double(smallest) + " m escape; keep it below " +
        fmt_double(p.ring_radius_m * (smallest + p.wall_disk_diameter_m) / p.wall_spacing_m) +
        " m");
  const CouetteLayout L = couette_layout(p);
  constexpr double kHexagonal = 0.9068996821171089;  // π / (2√3), densest disk packing
  if (L.packing_fraction > kHexagonal)
    throw InputError(path +
                     ": keys 'disks.n_small', 'disks.n_large': more disks than fit the ring "
                     "(packing fraction " +
                     fmt_double(L.packing_fraction) + " above the hexagonal limit 0.9069)");
  c.watchdog.max_overlap_m = overlap_fraction * std::min(p.n_small > 0 ? p.small.diameter_m : 1.0,
                                                         p.n_large > 0 ? p.large.diameter_m : 1.0);
  c.watchdog.annulus = true;
  c.watchdog.inner_radius_m = p.wheel_radius_m;
  c.watchdog.ring_margin_m = 0.5 * p.wall_disk_diameter_m;
  if (p.n_small > 0) free_masses.push_back(p.small.mass_kg);
  if (p.n_large > 0) free_masses.push_back(p.large.mass_kg);
  has_immovable = true;
}

// The particles scene's file (relative to the config), read for its masses and sizes.
void read_particles(Config& c, double overlap_fraction, std::vector<double>& free_masses,
                    bool& has_immovable) {
  const std::string& path = c.path;
  std::string file = std::get<std::string>(c.values.at("particles.file"));
  if (file.empty())
    throw InputError(path + ": key 'particles.file' is required for scene 'particles'");
  std::filesystem::path fp(file);
  if (fp.is_relative())
    fp = std::filesystem::absolute(std::filesystem::path(path).parent_path() / fp);
  c.particles_file = fp.lexically_normal().string();
  c.values["particles.file"] = c.particles_file;
  c.particles_until_s = real(c, "particles.until");
  if (!std::filesystem::is_regular_file(c.particles_file))
    throw InputError(path + ": key 'particles.file' names " + c.particles_file +
                     ", which is not a readable file");
  std::set<double> masses;
  double smallest = std::numeric_limits<double>::infinity();
  for (const DiskRecord& r : read_particles_csv(c.particles_file)) {
    if (r.fixed) {
      has_immovable = true;
    } else {
      if (r.mass > 0.0) masses.insert(r.mass);
      smallest = std::min(smallest, r.diameter);
    }
  }
  if (std::isfinite(smallest)) c.watchdog.max_overlap_m = overlap_fraction * smallest;
  free_masses.assign(masses.begin(), masses.end());
  if (free_masses.empty())
    throw InputError(c.particles_file +
                     ": no free disk: every row has column 'fixed' = 1 or column 'mass' <= 0");
}

// dt from time.dt or from the shortest contact, held to velocity Verlet's stability limit.
void choose_dt(Config& c, const std::vector<double>& free_masses, bool has_immovable) {
  const std::string& path = c.path;
  const PairTiming shortest = shortest_contact(c, free_masses, has_immovable);
  if (!std::isfinite(shortest.contact_duration_s))
    throw InputError(path +
                     ": keys 'contact.gamma_n', 'contact.k_n': the contact is overdamped "
                     "(gamma_n^2 >= 4 k_n m_r), so no contact duration exists" +
                     (c.scene == Scene::particles
                          ? " for the masses in column 'mass' of " + c.particles_file
                          : std::string()));
  const double dt_given = real(c, "time.dt");
  c.model.dt_s = dt_given > 0.0 ? dt_given : shortest.contact_duration_s / c.dt_per_contact;
  c.values["time.dt"] = c.model.dt_s;  // resolved: re-reading the file gives the same dt
  if (c.model.dt_s > shortest.dt_limit_s())
    throw InputError(
        path + ": key '" + std::string(dt_given > 0.0 ? "time.dt" : "time.steps_per_contact") +
        "': dt = " + fmt_double(c.model.dt_s) + " s is above the stability limit 2/omega_0 = " +
        fmt_double(shortest.dt_limit_s()) + " s of velocity Verlet for the stiffest pair");
}

}  // namespace

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  Config c;
  c.path = path;
  const Given given = read_given(path, overrides);
  std::string scene;
  c.scene = scene_of(given, scene);
  check_values(c, given, scene);
  read_model(c);
  const double overlap_fraction = real(c, "watchdog.max_overlap");
  std::vector<double> free_masses;
  bool has_immovable = false;
  if (c.scene == Scene::couette)
    read_couette(c, overlap_fraction, free_masses, has_immovable);
  else
    read_particles(c, overlap_fraction, free_masses, has_immovable);
  choose_dt(c, free_masses, has_immovable);
  return c;
}

std::string resolved_toml(const Config& c) {
  std::ostringstream os;
  os << "# shearcell resolved config: every key, every default filled in.\n";
  os << "# read from " << c.path << "\n";
  // Sections in the order they first appear in the schema, each written once.
  std::vector<std::string> sections;
  for (const KeySpec& k : config_schema()) {
    const std::string key = k.key;
    const auto dot = key.find('.');
    const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) sections.push_back(sec);
  }
  for (const std::string& sec : sections) {
    if (!sec.empty()) os << "\n[" << sec << "]\n";
    for (const KeySpec& k : config_schema()) {
      const std::string key = k.key;
      const auto dot = key.find('.');
      if ((dot == std::string::npos ? "" : key.substr(0, dot)) != sec) continue;
      const auto it = c.values.find(k.key);
      if (it == c.values.end()) continue;
      os << (dot == std::string::npos ? key : key.substr(dot + 1)) << " = "
         << value_text(it->second) << "\n";
    }
  }
  return os.str();
}

std::string schema_markdown() {
  std::ostringstream os;
  os << "| key | type | unit | default | scenes | meaning |\n|---|---|---|---|---|---|\n";
  for (const KeySpec& k : config_schema())
    os << "| `" << k.key << "` | " << type_name(k.type) << " | " << k.unit << " | `" << k.fallback
       << "` | " << k.scenes << " | " << k.meaning << " |\n";
  return os.str();
}

std::string config_value_text(const ConfigValue& v) {
  return value_text(v);
}

}  // namespace shearcell
