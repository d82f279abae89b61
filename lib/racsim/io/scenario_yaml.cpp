#include "racsim/io/scenario_yaml.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <sys/stat.h>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/input_file.h"
#include "racsim/io/urdf_reader.h"
#include "racsim/io/yaml_guard.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_arm.h"
#include "racsim/model/serial_description.h"
#include "racsim/sim/plant_checks.h"

namespace racsim::io {

namespace {

/// A duplicate key anywhere in the tree is an error at its second occurrence.
void reject_duplicates(const YAML::Node& n, const std::string& path, const Source& src) {
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
      const std::string p = path.empty() ? key : path + "." + key;
      auto [pos, fresh] = seen.emplace(key, it->first.Mark());
      if (!fresh)
        fail(it->first, p, src,
             "duplicate key (first at line " + std::to_string(pos->second.line + 1) + ", column " +
                 std::to_string(pos->second.column + 1) + ")");
      reject_duplicates(it->second, p, src);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) reject_duplicates(n[i], path + "." + std::to_string(i), src);
  }
}

bool is_index(const std::string& s) { return !s.empty() && std::all_of(s.begin(), s.end(), ::isdigit); }
/// A list index as a number; past any list's length (a list has far fewer than 10⁹ items) it saturates.
std::size_t index_value(const std::string& s) { return s.size() > 9 ? std::size_t{1000000000} : std::stoul(s); }

/// "file:LINE:COL" of a mark (the file alone for a null mark).
std::string file_where(const std::string& file, const YAML::Mark& m) {
  if (m.is_null()) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

/// Applies "a.b.c=value" to the tree; records the path as overridden.
void apply_set(YAML::Node& root, const std::string& assignment, Source& src) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected PATH=VALUE (e.g. controller.adaptation.P=40)");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
    throw InputError("--set " + path + ": empty component in the key path");
  guard_yaml(text, [&](const YAML::Mark& m) {
    return "--set " + path + (m.is_null() ? std::string() : " (value, column " + std::to_string(m.column + 1) + ")");
  });
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + path + ": the value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw InputError("--set " + path + ": empty component in the key path");
    parts.push_back(p);
  }
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    walked += (walked.empty() ? "" : ".") + p;
    if (cur.IsSequence() && is_index(p)) {
      const std::size_t k = index_value(p);
      if (k >= cur.size())
        throw InputError("--set " + path + ": " + walked + ": index out of range (the list has " +
                         std::to_string(cur.size()) + " entries)");
      if (last) {
        cur[k] = value;
      } else {
        YAML::Node next = cur[k];
        cur.reset(next);
      }
    } else {
      if (!cur.IsMap() && !cur.IsNull())
        throw InputError("--set " + path + ": " + walked + ": the parent is not a mapping");
      if (last) {
        cur[p] = value;
      } else {
        if (!cur[p]) cur[p] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = cur[p];
        cur.reset(next);
      }
    }
  }
  src.overridden.insert(path);
}

// The node at a dotted path under root (list items by index), or an undefined node.
YAML::Node node_at(const YAML::Node& root, std::initializer_list<std::string> path) {
  YAML::Node cur = root;
  for (const auto& part : path) {
    YAML::Node next;
    if (cur.IsMap() && cur[part]) next = cur[part];
    else if (cur.IsSequence() && is_index(part) && index_value(part) < cur.size())
      next = cur[index_value(part)];
    else return YAML::Node();
    cur.reset(next);
  }
  return cur;
}

// The checks that need the arm's joint count, before its drives are applied: at most
// kMaxJoints joints, one drive value per joint (or one for all), link names unique (events
// name them), the tool on a link that exists.
void check_arm(const model::PlantConfig& p, const model::SerialDescription& d, const YAML::Node& root,
               const Source& src) {
  const bool urdf = !p.urdf.empty();
  const int n = d.dof();
  const YAML::Node plant = node_at(root, {"plant"});
  if (n > kMaxJoints)
    fail(node_at(plant, {urdf ? "urdf" : "dh"}), urdf ? "plant.urdf" : "plant.dh", src,
         std::to_string(n) + " joints; racsim takes 1 to " + std::to_string(kMaxJoints));
  const std::pair<const char*, const Diag*> drives[] = {{"Jm", &p.drives.Jm},
                                                        {"G", &p.drives.G},
                                                        {"B", &p.drives.B},
                                                        {"Tc_pos", &p.drives.Tc_pos},
                                                        {"Tc_neg", &p.drives.Tc_neg}};
  for (const auto& [key, v] : drives)
    if (!v->fits(n))
      fail(node_at(plant, {"drives", key}), std::string("plant.drives.") + key, src,
           "expected a scalar or " + std::to_string(n) + " values, one per joint (the arm has " + std::to_string(n) +
               " joints), found " + std::to_string(v->values.size()));
  for (std::size_t i = 0; i < d.links.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (d.links[i].name == d.links[j].name) {
        const std::string what = "link " + std::to_string(i + 1) + " is named '" + d.links[i].name + "' as link " +
                                 std::to_string(j + 1) + " is: events name the links, so their names must differ";
        if (urdf) fail(node_at(plant, {"urdf"}), "plant.urdf", src, what);
        // At a name the user wrote (the other is the default link<i>), else at the link itself.
        for (const std::size_t k : {i, j})
          if (const YAML::Node n = node_at(plant, {"links", std::to_string(k), "name"}); n && n.Mark().line >= 0)
            fail(n, "plant.links." + std::to_string(k) + ".name", src, what);
        fail(node_at(plant, {"links", std::to_string(i)}), "plant.links." + std::to_string(i), src,
             what + " (the default name link" + std::to_string(i + 1) + ")");
      }
  if (p.tool) {
    try {
      model::link_index(d, p.tool->link);
    } catch (const std::invalid_argument& e) {
      fail(node_at(plant, {"tool", "link"}), "plant.tool.link", src, e.what());
    }
  }
}

// Every derived quantity of the arm finite: each link's parallel-axis terms (m c, m |c|^2), the
// joint frames' offsets, and the mass matrix and gravity load at q = 0 (inputs finite one by one
// can still overflow: m = 1e300 at 1e10 m).
void check_arm_finite(const model::PlantConfig& p, const YAML::Node& root, const Source& src) {
  const bool urdf = !p.urdf.empty();
  const YAML::Node plant = node_at(root, {"plant"});
  const auto& d = *p.arm;
  auto refuse = [&](const std::string& what) {
    const YAML::Node at = node_at(plant, {urdf ? "urdf" : "dh"});
    fail(at ? at : plant, urdf ? "plant.urdf" : "plant.dh", src,
         what + ": not finite in double precision (an input too large for the arm's dynamics)");
  };
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    const auto& l = d.links[i];
    const double parallel = l.m * l.c.squaredNorm();
    if (!std::isfinite(parallel) || !(l.m * l.c).allFinite() || !l.Ic.allFinite() || !l.pA.allFinite() ||
        !l.pP.allFinite() || !l.RA.allFinite() || !l.RP.allFinite())
      refuse("link " + l.name + ": its mass, centre of mass, inertia or frame offsets");
  }
  const model::SerialArm arm(p.arm);
  const JVec q0 = JVec::Zero(d.dof());
  if (!arm.mass_matrix(q0).allFinite()) refuse("the mass matrix at q = 0");
  if (!arm.gravity_torque(q0).allFinite()) refuse("the gravity load at q = 0");
}

/// read_urdf(path), from a process-wide cache of the files read: a sweep reads its URDF once, in
/// the parent before its workers fork (5.7 ms a read for the PUMA's, docs/performance.md), not at
/// every point. A file is read again when its size, modification time or inode changed.
model::SerialDescription cached_urdf(const std::string& path) {
  struct Entry {
    std::string path;
    struct stat st;
    model::SerialDescription d;
  };
  static std::mutex mutex;
  static std::vector<Entry> cache;  // a handful of files at most
  struct stat st {};
  const bool known = ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  auto same = [&](const struct stat& a) {
    return a.st_size == st.st_size && a.st_ino == st.st_ino && a.st_dev == st.st_dev &&
           a.st_mtim.tv_sec == st.st_mtim.tv_sec && a.st_mtim.tv_nsec == st.st_mtim.tv_nsec;
  };
  if (known) {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& e : cache)
      if (e.path == path && same(e.st)) return e.d;
  }
  std::vector<std::string> warnings;  // not reported by a load (racsim check lists them)
  model::SerialDescription d = read_urdf(path, &warnings);
  if (known) {
    const std::lock_guard<std::mutex> lock(mutex);
    cache.erase(std::remove_if(cache.begin(), cache.end(), [&](const Entry& e) { return e.path == path; }), cache.end());
    cache.push_back(Entry{path, st, d});
  }
  return d;
}

bool same_link(const model::SerialLink& a, const model::SerialLink& b) {
  return a.joint == b.joint && a.name == b.name && a.prismatic == b.prismatic && a.RA == b.RA && a.pA == b.pA &&
         a.RP == b.RP && a.pP == b.pP && a.offset == b.offset && a.m == b.m && a.c == b.c && a.Ic == b.Ic &&
         a.Jm == b.Jm && a.G == b.G && a.B == b.B && a.Tc_pos == b.Tc_pos && a.Tc_neg == b.Tc_neg &&
         a.damping == b.damping && a.friction == b.friction && a.lower == b.lower && a.upper == b.upper &&
         a.velocity == b.velocity && a.effort == b.effort;
}
// same_link compares every member: a member added to SerialLink must be added there (or two arms
// that differ in it would share one description, and its regressors' base set).
static_assert(sizeof(model::SerialLink) == 496,  // x86-64, libstdc++
              "SerialLink changed: update same_link");

/// One description object for equal arms: the loads of a sweep's points share it, and with it
/// the base parameter set its regressors find once per description object (a QR over a few
/// hundred regressor rows: 2 ms for the PUMA, docs/performance.md). The last few are kept.
std::shared_ptr<const model::SerialDescription> shared_arm(model::SerialDescription d) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const model::SerialDescription>> kept;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& k : kept)
    if (k->source == d.source && k->g0 == d.g0 && k->links.size() == d.links.size() &&
        std::equal(d.links.begin(), d.links.end(), k->links.begin(), same_link))
      return k;
  if (kept.size() == 8) kept.erase(kept.begin());
  kept.push_back(std::make_shared<const model::SerialDescription>(std::move(d)));
  return kept.back();
}

/// The serial arm of plant.urdf (read here, relative to the scenario's folder) or plant.dh.
void attach_arm(sim::Scenario& s, const YAML::Node& root, const Source& src) {
  auto& p = s.plant;
  model::SerialDescription d;
  if (!p.urdf.empty()) {
    namespace fs = std::filesystem;
    fs::path file(p.urdf);
    if (file.is_relative() && !src.file.empty() && src.file[0] != '<' && src.file[0] != '-')
      file = fs::path(src.file).parent_path() / file;
    try {
      d = cached_urdf(file.lexically_normal().string());
    } catch (const InputError& e) {
      fail(node_at(root, {"plant", "urdf"}), "plant.urdf", src, e.what());
    }
    p.urdf = fs::absolute(file).lexically_normal().string();  // the resolved scenario names the file read
  } else if (!p.dh.empty()) {
    d = model::serial_from_dh(p);
  } else {
    return;
  }
  check_arm(p, d, root, src);
  model::apply_drives_and_base(p, d);
  p.arm = shared_arm(std::move(d));
  check_arm_finite(p, root, src);
}

// The run's size, reported at the key that sets it: duration (or integrator.step when only
// the step was given); the logged bytes at logging.period when given.
void check_size(const sim::Scenario& s, const YamlReader& top, const LoadOptions& opts) {
  const double steps = sim::run_steps(s);
  const std::string at = top.has_path("duration") || !top.has_path("integrator.step") ? "duration" : "integrator.step";
  const std::string count = "duration / integrator.step = " + format_short(steps, 3) + " steps";
  top.check(steps <= sim::kMaxCountableSteps, at,
            count + ", more than racsim counts (" + format_short(sim::kMaxCountableSteps, 3) + ")");
  if (!opts.limits) return;
  top.check(steps <= opts.limits->max_steps, at,
            count + ", more than the limit of " + format_short(opts.limits->max_steps, 3) +
                " (raise it with --max-steps N)");
  if (!std::isfinite(opts.limits->max_log_bytes)) return;
  const sim::RunSize z = sim::estimate_run_size(s);
  top.check(z.bytes() <= opts.limits->max_log_bytes, top.has_path("logging.period") ? "logging.period" : at,
            "the run would log " + sim::run_size_text(z) + ", more than the limit of " +
                byte_size_text(opts.limits->max_log_bytes) +
                " (log less often with logging.period, or raise it with --max-log-bytes SIZE)");
}

}  // namespace

namespace {

/// The text's tree: guarded (yaml_guard.h), parsed, a mapping, without duplicate keys.
YAML::Node parse_root(const std::string& text, const Source& src) {
  guard_yaml(text, [&](const YAML::Mark& m) { return file_where(src.file, m); }, {kMaxScenarioBytes});
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(src.file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) fail(root, "", src, "expected a mapping of scenario keys, found " + describe(root));
  reject_duplicates(root, "", src);
  return root;
}

/// The scenario of a parsed tree (which the --sets edit).
sim::Scenario load_root(YAML::Node root, Source src, const LoadOptions& opts) {
  for (const auto& s : opts.sets) apply_set(root, s, src);
  sim::Scenario s;
  try {
    read(root, s, "", src, Spec{});
  } catch (const YAML::Exception& e) {  // a conversion the reader did not foresee: still bad input
    throw InputError(src.file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " +
                     e.msg);
  }
  if (opts.seed) s.noise.seed = *opts.seed;
  attach_arm(s, root, src);
  // Second phase: what needs the plant (joint counts, its parameters and regressors).
  const YamlReader top(root, "", src);
  s.warnings = sim::plant_checks(s, top);
  sim::resolve(s);
  check_size(s, top, opts);
  return s;
}

}  // namespace

sim::Scenario load_scenario_text(const std::string& text, const std::string& source, const LoadOptions& opts) {
  const Source src{source, {}};
  return load_root(parse_root(text, src), src, opts);
}

ParsedScenario::ParsedScenario(std::string text, std::string source) : text_(std::move(text)), source_(std::move(source)) {
  root_ = std::make_shared<const YAML::Node>(parse_root(text_, Source{source_, {}}));
}

sim::Scenario ParsedScenario::load(const LoadOptions& opts) const {
  return load_root(YAML::Clone(*root_), Source{source_, {}}, opts);
}

sim::Scenario load_scenario_file(const std::string& path, const LoadOptions& opts) {
  return load_scenario_text(read_text_file(path, kMaxScenarioBytes, "scenario file"), path, opts);
}

std::string to_yaml(const sim::Scenario& s) {
  YAML::Emitter out;
  write(out, s);
  return std::string(out.c_str()) + "\n";
}

std::vector<KeyInfo> scenario_keys() {
  std::vector<KeyInfo> keys;
  KeyLister l(&keys, "", true);
  sim::Scenario s;
  s.visit(l);
  return keys;
}

std::string key_unit(const std::string& path) {
  auto split = [](const std::string& p) {
    std::vector<std::string> out;
    std::stringstream ss(p);
    for (std::string c; std::getline(ss, c, '.');) out.push_back(c);
    return out;
  };
  const auto want = split(path);
  static const std::vector<KeyInfo> keys = scenario_keys();
  for (const auto& k : keys) {
    // "x[]" is x and then a list index; "<name>" is any one name.
    std::size_t w = 0;
    bool ok = true;
    for (const auto& c : split(k.path)) {
      if (w >= want.size()) {
        ok = false;
        break;
      }
      if (c.size() > 2 && c.compare(c.size() - 2, 2, "[]") == 0) {
        ok = want[w] == c.substr(0, c.size() - 2) && w + 1 < want.size() && is_index(want[w + 1]);
        w += 2;
      } else {
        ok = c == "<name>" || want[w] == c;
        ++w;
      }
      if (!ok) break;
    }
    if (ok && w == want.size()) return k.unit;
  }
  return {};
}

}  // namespace racsim::io
