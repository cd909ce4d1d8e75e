#include "sweep_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <set>

#include "input_error.hpp"
#include "json.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

bool glob_match(const char* pat, const char* s) {
  if (*pat == '\0') return *s == '\0';
  if (*pat == '*') return glob_match(pat + 1, s) || (*s != '\0' && glob_match(pat, s + 1));
  if (*s == '\0') return false;
  return (*pat == '?' || *pat == *s) && glob_match(pat + 1, s + 1);
}

// Paths or globs (in the file name only), relative to `base`, sorted.
std::vector<std::string> expand(const std::string& where, const fs::path& base,
                                const std::string& pattern) {
  fs::path p = fs::path(pattern).is_absolute() ? fs::path(pattern) : base / pattern;
  p = p.lexically_normal();
  const std::string name = p.filename().string();
  std::vector<std::string> out;
  if (name.find_first_of("*?") == std::string::npos) {
    if (!fs::is_regular_file(p)) throw InputError(where + ": no config file " + p.string());
    out.push_back(fs::absolute(p).string());
    return out;
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(p.parent_path(), ec))
    if (e.is_regular_file() && glob_match(name.c_str(), e.path().filename().string().c_str()))
      out.push_back(fs::absolute(e.path()).string());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(where + ": '" + pattern + "' matches no config file");
  return out;
}

toml::table parse_sweep_toml(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": cannot read the sweep file");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
}

// Every key of a sweep file is known, and in a section.
void require_known_keys(const std::string& path, const toml::table& t) {
  const std::set<std::string> known = {"sweep.configs", "sweep.set",       "sweep.threads_per_job",
                                       "branch.at",     "branch.key",      "branch.values",
                                       "branch.until",  "analysis.window", "analysis.every"};
  for (const auto& [section, node] : t) {
    const toml::table* sub = node.as_table();
    if (!sub)
      throw InputError(path + ":" + std::to_string(node.source().begin.line) + ": unknown key '" +
                       std::string(section.str()) + "' (sections: sweep, branch, analysis)");
    for (const auto& [key, value] : *sub) {
      const std::string full = std::string(section.str()) + "." + std::string(key.str());
      if (!known.count(full))
        throw InputError(path + ":" + std::to_string(value.source().begin.line) +
                         ": unknown key '" + full + "' (see configs/README.md, sweep files)");
    }
  }
}

using Where = std::function<std::string(const char*)>;  // "FILE: key 'K'"

// sweep.set: the key=value changes every member gets.
std::vector<std::string> read_sets(const toml::table& t, const Where& where) {
  std::vector<std::string> sets;
  if (const toml::node_view v = t.at_path("sweep.set"); v) {
    const toml::array* a = v.as_array();
    if (!a) throw InputError(where("sweep.set") + " must be an array of \"key=value\" strings");
    for (const auto& e : *a) {
      if (!e.is_string()) throw InputError(where("sweep.set") + " must hold strings");
      sets.push_back(*e.value<std::string>());
    }
  }
  return sets;
}

// One member per config file that sweep.configs names (globs expanded, sorted), each named
// by its file's stem.
void add_config_members(SweepFile& s, const toml::array& configs,
                        const std::vector<std::string>& sets, const Where& where) {
  const fs::path base = fs::absolute(s.path).parent_path();
  std::set<std::string> names;
  for (const auto& e : configs) {
    if (!e.is_string()) throw InputError(where("sweep.configs") + " must hold strings");
    for (const std::string& file : expand(where("sweep.configs"), base, *e.value<std::string>())) {
      SweepMember m;
      m.name = fs::path(file).stem().string();
      if (!names.insert(m.name).second)
        throw InputError(where("sweep.configs") + ": two configs named " + m.name);
      m.config = file;
      m.sets = sets;
      s.members.push_back(m);
    }
  }
}

// [branch]: each config member branched at branch.at once per value of branch.key.
void add_branch_members(SweepFile& s, const toml::table& t, const Where& where) {
  const auto at = t.at_path("branch.at").value<double>();
  const auto until = t.at_path("branch.until").value<double>();
  const auto key = t.at_path("branch.key").value<std::string>();
  const toml::array* values = t.at_path("branch.values").as_array();
  if (!at || *at < 0) throw InputError(where("branch.at") + " must be a time >= 0 in s");
  if (!until || *until <= *at) throw InputError(where("branch.until") + " must be after branch.at");
  if (!key) throw InputError(where("branch.key") + " must be a config key (a string)");
  if (!values || values->empty())
    throw InputError(where("branch.values") + " must be a non-empty array of numbers");
  const std::size_t runs = s.members.size();
  for (std::size_t r = 0; r < runs; ++r)
    for (const auto& v : *values) {
      const auto x = v.value<double>();
      if (!x) throw InputError(where("branch.values") + " must hold numbers");
      SweepMember b;
      b.base = s.members[r].name;
      b.name = b.base + "-" + *key + "-" + number_text(*x);
      b.branch_at_s = *at;
      b.branch_until_s = *until;
      b.branch_set = *key + "=" + number_text(*x);
      s.members.push_back(b);
    }
}

// [analysis]: the window and the relaxation windows' length.
void read_analysis(SweepFile& s, const toml::table& t, const Where& where) {
  if (const toml::node_view v = t.at_path("analysis.window"); v) {
    if (!v.is_string()) throw InputError(where("analysis.window") + " must be \"T0:T1\"");
    s.window = *v.value<std::string>();
  }
  if (const toml::node_view v = t.at_path("analysis.every"); v) {
    const auto e = v.value<double>();
    if (!e || *e < 0) throw InputError(where("analysis.every") + " must be a time >= 0 in s");
    s.window_every_s = *e;
  }
}

}  // namespace

SweepFile load_sweep(const std::string& path) {
  const toml::table t = parse_sweep_toml(path);
  require_known_keys(path, t);
  const Where where = [&](const char* key) { return path + ": key '" + std::string(key) + "'"; };
  SweepFile s;
  s.path = path;
  const toml::array* configs = t.at_path("sweep.configs").as_array();
  if (!configs || configs->empty())
    throw InputError(where("sweep.configs") + " must be a non-empty array of paths or globs");
  const std::vector<std::string> sets = read_sets(t, where);
  if (const toml::node_view v = t.at_path("sweep.threads_per_job"); v) {
    if (!v.is_integer() || *v.value<std::int64_t>() < 1)
      throw InputError(where("sweep.threads_per_job") + " must be an integer >= 1");
    s.threads_per_job = static_cast<int>(*v.value<std::int64_t>());
  }
  add_config_members(s, *configs, sets, where);
  if (t.contains("branch")) add_branch_members(s, t, where);
  read_analysis(s, t, where);
  return s;
}

}  // namespace shearcell
