#pragma once
// Scene configs in TOML: a schema of every key (type, unit, default, rule, meaning),
// validation that names file, key and rule, and the resolved config with every default
// filled in. The schema is the one source of the key reference (configs/README.md).

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "couette_scene.hpp"
#include "model.hpp"
#include "phase_plan.hpp"
#include "watchdog.hpp"

namespace shearcell {

enum class Scene { couette, particles };

using ConfigValue = std::variant<bool, std::int64_t, double, std::string>;

struct KeySpec {
  const char* key;       // dotted, e.g. "contact.k_n"
  char type;             // 'r' real, 'i' integer, 'b' boolean, 's' string
  const char* fallback;  // default, as TOML text
  const char* unit;
  const char* rule;    // "positive", "non-negative", "any", "scene", "file", "optional-file"
  const char* scenes;  // "couette", "particles" or "all"
  const char* meaning;
};

const std::vector<KeySpec>& config_schema();

struct Config {
  std::string path;  // where it was read from
  Scene scene = Scene::couette;
  std::map<std::string, ConfigValue> values;  // every key that applies, defaults filled in

  CouetteParams couette;
  CouetteProtocol protocol;
  std::string particles_file;  // absolute path
  double particles_until_s = 0.0;
  Model model;
  double dt_per_contact = 50.0;
  double progress_every_s = 5.0;
  double checkpoint_every_s = 10.0;
  double frame_every_s = 0.5;
  std::uint64_t watchdog_every = 100;
  WatchdogLimits watchdog;

  double until_s() const { return scene == Scene::couette ? protocol.until_s : particles_until_s; }
};

// Read and validate CONFIG, then apply `key=value` overrides. Throws InputError.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved config as TOML: every key, every default, doubles in round-trip precision.
std::string resolved_toml(const Config& config);

// A value as TOML text (doubles in round-trip precision).
std::string config_value_text(const ConfigValue& v);

// Markdown reference of every key.
std::string schema_markdown();

}  // namespace shearcell
