// Issue 16, part 3: random valid configurations through `rotorbeam run` (property-based).
// Every key of config_keys() gets a value inside its documented range (a key without a
// generator here fails the test, so a new key must be given one); each run must end with
// exit status 0 or 1 (never 2 for a valid configuration, never a signal), write a
// summary.json with a "status", and only finite numbers in every row of timeseries.csv and
// beam.csv (a diverged run writes its last finite state as its last row).
//
// Two tiers: 30 cases in the integration tier, 500 in the slow one (60 when ROTORBEAM_SANITIZED
// is set, as scripts/sanitize.sh does). ROTORBEAM_RANDOM_CONFIGS=count and
// ROTORBEAM_RANDOM_SEED=seed (default: fixed, printed) reproduce a run; a failing configuration
// is printed in full as TOML.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "cli_support.hpp"
#include "rotorbeam/config/config.hpp"

namespace rotorbeam::testing {
namespace {

using Values = std::map<std::string, std::string>;  // key -> TOML value text

std::string number_text(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  std::string s = text.str();
  if (s.find_first_of(".eE") == std::string::npos && s.find("inf") == std::string::npos &&
      s.find("nan") == std::string::npos) {
    s += ".0";
  }
  return s;
}

std::string quoted(const std::string& text) { return "\"" + text + "\""; }

// The TOML text of a configuration: one [section] per key prefix (control.model.x is
// [control.model]).
std::string toml_of(const Values& values) {
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> sections;
  for (const auto& [key, value] : values) {
    const std::size_t dot = key.rfind('.');
    sections[key.substr(0, dot)].emplace_back(key.substr(dot + 1), value);
  }
  std::string text;
  for (const auto& [section, rows] : sections) {
    text += "[" + section + "]\n";
    for (const auto& [name, value] : rows) text += name + " = " + value + "\n";
  }
  return text;
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform(double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(engine_);
  }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(engine_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  template <typename T>
  const T& pick(const std::vector<T>& items) {
    return items[static_cast<std::size_t>(integer(0, static_cast<int>(items.size()) - 1))];
  }

 private:
  std::mt19937_64 engine_;
};

double as_number(const Values& v, const std::string& key) {
  return std::strtod(v.at(key).c_str(), nullptr);
}
bool is(const Values& v, const std::string& key, const std::string& name) {
  const auto found = v.find(key);
  return found != v.end() && found->second == quoted(name);
}

// The shape of one configuration, drawn first: the sizes and the corners it visits.
struct Shape {
  bool sdre = false;
  bool huge_nodes = false;  // 1001 nodes, a tiny time.end
};

// A factor around 1, now and then an extreme corner (×1e3 or ×1e-3).
double factor(Random& r, double corner_chance = 0.08) {
  if (r.chance(corner_chance)) return r.chance(0.5) ? 1e3 : 1e-3;
  return r.log_uniform(0.5, 2.0);
}

using Generator = std::function<std::string(Random&, const Values&, const Shape&)>;

Generator scaled(double base, double corner_chance = 0.08) {
  return [=](Random& r, const Values&, const Shape&) {
    return number_text(base * factor(r, corner_chance));
  };
}
Generator uniform(double a, double b) {
  return [=](Random& r, const Values&, const Shape&) { return number_text(r.uniform(a, b)); };
}
Generator flag() {
  return [](Random& r, const Values&, const Shape&) {
    return std::string(r.chance(0.5) ? "true" : "false");
  };
}
// A state weight: around its default, sometimes 0 (documented: zero or positive).
Generator state_weight(double base) {
  return [=](Random& r, const Values&, const Shape&) {
    return number_text(r.chance(0.1) ? 0.0 : base * r.log_uniform(0.1, 10.0));
  };
}

// The generators of the keys that are not closed choices (and of the choices whose values
// depend on others), in the table's order: a generator sees the values drawn before it.
const std::map<std::string, Generator>& generators() {
  static const std::map<std::string, Generator> table = [] {
    std::map<std::string, Generator> g;
    g["beam.youngs_modulus"] = scaled(2.1e11, 0.15);  // very stiff and very soft beams
    g["beam.area_moment"] = scaled(1.2358e-10, 0.0);
    g["beam.density"] = scaled(7860.0, 0.0);
    g["beam.area"] = scaled(9.75e-5, 0.0);
    g["beam.length"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.log_uniform(0.3, 2.0));
    };
    g["beam.chord"] = scaled(0.025, 0.0);
    // Strictly between -90 and 90 deg (a warning above 5° for the flat plate).
    g["beam.alpha_deg"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.1) ? r.uniform(-89.0, 89.0) : r.uniform(-5.0, 5.0));
    };
    g["beam.centrifugal_stiffening"] = flag();
    // [blade]: the uniform [beam] (a table refuses the beam keys drawn above), and no damping
    // (it lowers an FD mesh's RK4 bound (D87a), which the time.step draws below do not know).
    // Tables and damping have their own tests (blade_properties_config_test.cpp,
    // section_properties_test.cpp, cli_errors_test.cpp).
    g["blade.properties"] = [](Random&, const Values&, const Shape&) { return quoted(""); };
    g["blade.damping_ratio"] = [](Random&, const Values&, const Shape&) {
      return std::string("0.0");
    };
    g["hub.radius"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.1) ? 0.0 : r.uniform(0.01, 0.2));
    };
    g["hub.mass"] = scaled(1.0, 0.15);  // tiny and huge hubs
    g["hub.inertia"] = scaled(0.005, 0.15);
    // A driven hub sometimes, in open loop only (the SDRE needs the torque as an input).
    g["hub.motion"] = [](Random& r, const Values&, const Shape& s) {
      return quoted(!s.sdre && r.chance(0.2) ? "prescribed" : "free");
    };
    g["hub.spin_up_speed"] = uniform(0.0, 100.0);
    g["hub.spin_up_time"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.log_uniform(0.01, 2.0));
    };
    g["hub.speed_file"] = [](Random&, const Values&, const Shape&) { return quoted(""); };
    g["environment.gravity"] = uniform(0.0, 20.0);
    g["environment.air_density"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.1) ? 0.0 : 1.184 * r.log_uniform(0.5, 2.0));
    };
    g["aerodynamics.inflow"] = [](Random& r, const Values& v, const Shape&) {
      // uniform and bem need air (blade_element.cpp).
      if (as_number(v, "environment.air_density") <= 0.0) return quoted("none");
      return quoted(r.pick(std::vector<std::string>{"none", "uniform", "bem"}));
    };
    g["aerodynamics.lift_slope"] = uniform(3.0, 7.0);
    g["aerodynamics.zero_lift_angle_deg"] = uniform(-3.0, 3.0);
    g["aerodynamics.drag0"] = uniform(0.0, 0.05);
    g["aerodynamics.drag2"] = uniform(0.0, 2.0);
    // C_D = c_d0 + c_d1 α + c_d2 α² ≥ 0 for every α: |c_d1| ≤ 2√(c_d0 c_d2), which the
    // validation demands (RegressionLinearPolarNegativeDragIsRefused): valid values only.
    g["aerodynamics.drag1"] = [](Random& r, const Values& v, const Shape&) {
      const double bound =
          2.0 * std::sqrt(as_number(v, "aerodynamics.drag0") * as_number(v, "aerodynamics.drag2"));
      return number_text(r.uniform(-1.0, 1.0) * std::min(0.1, bound));
    };
    g["aerodynamics.polar_file"] = [](Random&, const Values& v, const Shape&) {
      return is(v, "aerodynamics.polar", "table")
                 ? quoted(std::string(ROTORBEAM_SOURCE_DIR) + "/data/polars/naca0012.csv")
                 : quoted("");
    };
    g["aerodynamics.tip_loss"] = flag();
    g["aerodynamics.root_loss"] = [](Random& r, const Values& v, const Shape&) {
      // Needs hub.radius > 0.
      return std::string(as_number(v, "hub.radius") > 0.0 && r.chance(0.5) ? "true" : "false");
    };
    g["rotor.blades"] = [](Random& r, const Values&, const Shape&) {
      return std::to_string(r.integer(1, 4));
    };
    g["rotor.twist_deg"] = [](Random& r, const Values& v, const Shape&) {
      const double twist = r.uniform(-10.0, 10.0);  // the tip's pitch strictly inside ±90°
      return number_text(std::abs(as_number(v, "beam.alpha_deg") + twist) < 89.0 ? twist : 0.0);
    };
    g["discretization.nodes"] = [](Random& r, const Values&, const Shape& s) {
      if (s.huge_nodes) return std::string("1001");
      return std::to_string(r.chance(0.2) ? 5 : r.integer(5, s.sdre ? 13 : 31));
    };
    g["discretization.modes"] = [](Random& r, const Values&, const Shape& s) {
      if (s.sdre) return std::to_string(r.integer(1, 5));
      if (r.chance(0.1)) return std::string(r.chance(0.5) ? "1" : "40");
      return std::to_string(r.integer(1, 8));
    };
    g["discretization.tip_load_points"] = [](Random& r, const Values& v, const Shape&) {
      // Finite differences only (the assumed modes refuse anything but 0).
      if (is(v, "discretization.method", "assumed-modes") || !r.chance(0.3))
        return std::string("0");
      return std::to_string(r.integer(1, 60));
    };
    g["initial.height"] = uniform(-1.0, 1.0);
    g["initial.climb_rate"] = uniform(-1.0, 1.0);
    g["initial.angle_deg"] = uniform(-180.0, 180.0);
    g["initial.angular_velocity"] = [](Random& r, const Values& v, const Shape&) {
      // A driven hub starts at the spin-up's θ̇(0) = 0.
      return number_text(is(v, "hub.motion", "prescribed") ? 0.0 : r.uniform(0.0, 100.0));
    };
    g["initial.tip_deflection"] = [](Random& r, const Values& v, const Shape&) {
      // "" leaves the key out: the default −0.0630·cos α.
      if (r.chance(0.5)) return std::string();
      return number_text(r.uniform(-0.05, 0.05) * as_number(v, "beam.length"));
    };
    g["control.torque"] = [](Random& r, const Values& v, const Shape&) {
      // A driven hub's torque is the drive's, not an input.
      return number_text(is(v, "hub.motion", "prescribed") ? 0.0 : r.uniform(-1.0, 1.0));
    };
    g["control.force"] = uniform(-20.0, 20.0);
    g["control.omega_ref"] = uniform(0.0, 100.0);
    g["control.ramp_time"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.5) ? 0.0 : r.uniform(0.0, 0.05));
    };
    g["control.q_angle"] = state_weight(1e5);
    g["control.q_speed"] = state_weight(1e6);
    g["control.q_deflection"] = state_weight(5e3);
    g["control.q_deflection_rate"] = state_weight(2.5e7);
    g["control.q_height"] = state_weight(1e5);
    g["control.q_climb_rate"] = state_weight(2.5e4);
    g["control.r_torque"] = [](Random& r, const Values&, const Shape&) {
      return number_text(200.0 * r.log_uniform(0.1, 10.0));
    };
    g["control.r_force"] = g["control.r_torque"];
    // The PD law's gains (used with control.mode = "pd", which the shapes do not pick).
    g["control.pd_kp"] = [](Random& r, const Values&, const Shape&) {
      return number_text(4000.0 * r.log_uniform(0.1, 10.0));
    };
    g["control.pd_kd"] = [](Random& r, const Values&, const Shape&) {
      return number_text(150.0 * r.log_uniform(0.1, 10.0));
    };
    // The scheduled LQR's grid covers the reference; the finite-horizon controller gets one
    // horizon or the other.
    g["control.schedule_speeds"] = [](Random& r, const Values& v, const Shape&) {
      if (!is(v, "control.mode", "lqr-scheduled")) return std::string("[]");
      // Three speeds over the reference: θ̇(0) to ω_d along a ramp, ω_d alone for a step.
      const double omega = as_number(v, "control.omega_ref");
      const bool ramp = as_number(v, "control.ramp_time") > 0.0;
      const double start = ramp ? as_number(v, "initial.angular_velocity") : omega;
      const double low = std::min(start, omega), high = std::max(start, omega) + r.uniform(1, 10);
      return "[" + number_text(low) + ", " + number_text(0.5 * (low + high)) + ", " +
             number_text(high) + "]";
    };
    g["control.horizon"] = [](Random& r, const Values& v, const Shape&) {
      const bool receding = is(v, "control.mode", "finite-horizon") && r.chance(0.5);
      return number_text(receding ? r.log_uniform(0.005, 2.0) : 0.0);
    };
    g["control.final_time"] = [](Random& r, const Values& v, const Shape&) {
      const bool fixed =
          is(v, "control.mode", "finite-horizon") && as_number(v, "control.horizon") == 0.0;
      return number_text(fixed ? r.uniform(0.005, 0.1) : 0.0);
    };
    g["control.q_final_scale"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.3) ? 1.0 : r.log_uniform(0.01, 100.0));
    };
    // A climb reference needs the force (D99).
    g["control.climb_rate_ref"] = [](Random& r, const Values& v, const Shape&) {
      const bool force = is(v, "control.inputs", "force+torque");
      return number_text(force && r.chance(0.4) ? r.uniform(-1.0, 1.0) : 0.0);
    };
    g["control.climb_start"] = uniform(0.0, 0.03);
    g["control.climb_end"] = [](Random& r, const Values& v, const Shape&) {
      if (r.chance(0.5)) return number_text(0.0);
      return number_text(as_number(v, "control.climb_start") + r.uniform(0.001, 0.02));
    };
    g["control.rate_hz"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.5) ? 0.0 : r.uniform(100.0, 2000.0));
    };
    g["control.torque_limit"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.chance(0.5) ? 0.0 : r.log_uniform(0.1, 10.0));
    };
    g["control.export_riccati_at"] = [](Random& r, const Values&, const Shape&) {
      return std::string(r.chance(0.05) ? "[0.0]" : "[]");
    };
    g["control.model.method"] = [](Random& r, const Values&, const Shape&) {
      if (r.chance(0.6)) return quoted("");
      return quoted(r.chance(0.5) ? "finite-difference" : "assumed-modes");
    };
    g["control.model.nodes"] = [](Random& r, const Values&, const Shape&) {
      return std::to_string(r.chance(0.6) ? 0 : r.integer(5, 13));
    };
    g["control.model.modes"] = [](Random& r, const Values&, const Shape&) {
      return std::to_string(r.chance(0.6) ? 0 : r.integer(1, 5));
    };
    g["time.end"] = [](Random& r, const Values& v, const Shape& s) {
      // The automatic step shrinks with the highest frequency: keep the costly corners short.
      const bool many_modes = is(v, "discretization.method", "assumed-modes") &&
                              as_number(v, "discretization.modes") > 8;
      const bool stiff = as_number(v, "beam.youngs_modulus") > 1e13;
      if (s.huge_nodes || (many_modes && stiff)) return number_text(r.uniform(2e-5, 5e-5));
      if (many_modes || stiff) return number_text(r.uniform(1e-3, 3e-3));
      return number_text(r.uniform(0.01, 0.05));
    };
    g["time.step"] = [](Random& r, const Values&, const Shape& s) {
      // 0 = automatic; an explicit step may well diverge (status "diverged", exit 1).
      return number_text(s.huge_nodes || r.chance(0.8) ? 0.0 : r.log_uniform(1e-6, 1e-4));
    };
    g["time.output_interval"] = [](Random& r, const Values& v, const Shape&) {
      return number_text(r.chance(0.7) ? 0.0 : r.uniform(0.0, as_number(v, "time.end")));
    };
    g["time.integrator"] = [](Random& r, const Values& v, const Shape& s) {
      // The error-controlled integrators refuse a time.step and, in closed loop, need a rate
      // (docs/integrators.md); their dense LU (implicit) stays small on a small mesh.
      const bool allowed = as_number(v, "time.step") == 0.0 &&
                           (!s.sdre || as_number(v, "control.rate_hz") > 0.0) &&
                           as_number(v, "discretization.nodes") <= 31;
      if (!allowed || r.chance(0.6)) return quoted("rk4");
      return quoted(r.chance(0.5) ? "adaptive" : "implicit");
    };
    g["time.rtol"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.log_uniform(1e-9, 1e-3));
    };
    g["time.atol"] = [](Random& r, const Values&, const Shape&) {
      return number_text(r.log_uniform(1e-12, 1e-6));
    };
    g["limits.tip_deflection"] = [](Random& r, const Values& v, const Shape&) {
      const double length = as_number(v, "beam.length");
      double tip = 0.0630;  // the default's bound
      if (const auto given = v.find("initial.tip_deflection"); given != v.end()) {
        tip = std::abs(std::strtod(given->second.c_str(), nullptr));
      }
      const double low = std::max(0.07, 2.0 * tip);
      return number_text(r.chance(0.6) || low >= length ? 0.0 : r.uniform(low, length));
    };
    return g;
  }();
  return table;
}

// The choices drawn before their generators' dependents (and with corners of their own).
Values draw(Random& r, Shape& shape) {
  Values v;
  shape.sdre = r.chance(0.4);
  shape.huge_nodes = !shape.sdre && r.chance(0.01);
  // drag1's range depends on drag2, which comes after it in the table.
  std::vector<const ConfigKey*> keys;
  for (const ConfigKey& key : config_keys()) {
    if (key.key != "aerodynamics.drag1") keys.push_back(&key);
  }
  for (const ConfigKey& key : config_keys()) {
    if (key.key == "aerodynamics.drag1") keys.push_back(&key);
  }
  for (const ConfigKey* entry : keys) {
    const ConfigKey& key = *entry;
    std::string value;
    if (key.key == "control.mode") {
      // The model-based modes: the SDRE, and the scheduled LQR and finite horizon on its design.
      const double pick = r.uniform(0.0, 1.0);
      value = quoted(!shape.sdre  ? "open-loop"
                     : pick < 0.6 ? "sdre"
                     : pick < 0.8 ? "lqr-scheduled"
                                  : "finite-horizon");
    } else if (const auto g = generators().find(key.key); g != generators().end()) {
      value = g->second(r, v, shape);
    } else if (!key.allowed.empty()) {
      value = quoted(r.pick(key.allowed));
    } else {
      ADD_FAILURE() << key.key << ": no generator in cli_random_configs_test.cpp; give the new key "
                    << "one within its documented range";
      continue;
    }
    if (!value.empty()) v[key.key] = value;
  }
  return v;
}

bool all_rows_finite(const fs::path& csv, std::string& problem) {
  std::ifstream in(csv);
  if (!in) {
    problem = "no " + csv.filename().string();
    return false;
  }
  std::string line;
  std::getline(in, line);  // the header
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end != field.c_str() && *end == '\0' && !std::isfinite(value)) {
        problem = csv.filename().string() + " row " + std::to_string(row) + ": " + line;
        return false;
      }
    }
  }
  return true;
}

class RandomConfigs : public CliFixture {
 protected:
  // `rotorbeam run` of `config` in its own folder `name` (stdout, stderr, out/ there).
  pid_t start(const std::string& name, const std::string& config) const {
    const fs::path folder = dir_ / name;
    fs::create_directories(folder);
    std::ofstream(folder / "config.toml") << config;
    std::vector<std::string> all = {
        ROTORBEAM_CLI, "run", (folder / "config.toml").string(), "--out", (folder / "out").string(),
        "--quiet"};
    std::vector<char*> argv;
    for (std::string& argument : all) argv.push_back(argument.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string out = (folder / "stdout.txt").string(),
                      err = (folder / "stderr.txt").string();
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int failed = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    EXPECT_EQ(failed, 0) << "cannot start " << ROTORBEAM_CLI;
    return failed == 0 ? pid : -1;
  }

  // The properties of a finished run; "" when they hold, else what failed.
  std::string check(const std::string& name, int status) const {
    const fs::path folder = dir_ / name;
    const std::string error = read_text(folder / "stderr.txt");
    // time.step above the RK4 stability bound (which depends on the whole configuration) is
    // refused as documented; that is the only exit 2 a generated configuration may get.
    if (status == 2 && error.find("stability bound") != std::string::npos) return {};
    if (status != 0 && status != 1) {
      return "exit status " + std::to_string(status) + (status > 128 ? " (a signal)" : "") + ": " +
             error;
    }
    const fs::path out = folder / "out";
    nlohmann::json summary;
    try {
      summary = nlohmann::json::parse(read_text(out / "summary.json"));
    } catch (const std::exception& e) {
      return std::string("no readable summary.json: ") + e.what() + "; stderr: " + error;
    }
    if (!summary.contains("status") || !summary["status"].is_string()) {
      return "summary.json has no status";
    }
    const std::string run_status = summary["status"];
    if ((status == 0) != (run_status == "ok")) {
      return "exit status " + std::to_string(status) + " with status \"" + run_status + "\"";
    }
    std::string problem;
    for (const char* file : {"timeseries.csv", "beam.csv"}) {
      if (!all_rows_finite(out / file, problem)) {
        return problem + " (status \"" + run_status + "\": " + summary.value("message", "") + ")";
      }
    }
    return {};
  }

  void expect_runs_clean(int count, std::uint64_t seed);

  std::string run_one(const std::string& config) const {
    const pid_t pid = start("case", config);
    int status = -1, raw = 0;
    if (pid > 0 && ::waitpid(pid, &raw, 0) == pid) {
      status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    }
    return check("case", status);
  }
};

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* text = std::getenv(name);
  return text != nullptr && *text != '\0' ? std::strtoull(text, nullptr, 10) : fallback;
}

// `count` random configurations from `seed`, two at a time (the CI machine's cores).
void RandomConfigs::expect_runs_clean(int count, std::uint64_t seed) {
  std::cout << "random configurations: " << count << ", ROTORBEAM_RANDOM_SEED=" << seed
            << std::endl;
  Random random(seed);
  std::vector<std::string> configs;
  for (int i = 0; i < count; ++i) {
    Shape shape;
    configs.push_back(toml_of(draw(random, shape)));
  }
  const auto started = std::chrono::steady_clock::now();
  const unsigned jobs = 2;
  std::map<pid_t, int> running;  // pid -> case
  std::map<int, std::chrono::steady_clock::time_point> begun;
  std::vector<std::pair<double, int>> durations;
  std::map<std::string, int> statuses;
  int next = 0, failures = 0;
  while (next < count || !running.empty()) {
    while (next < count && running.size() < jobs) {
      const pid_t pid = start("c" + std::to_string(next), configs[next]);
      if (pid <= 0) return;
      begun[next] = std::chrono::steady_clock::now();
      running[pid] = next++;
    }
    int raw = 0;
    const pid_t pid = ::waitpid(-1, &raw, 0);
    const auto found = running.find(pid);
    if (found == running.end()) continue;
    const int index = found->second;
    running.erase(found);
    durations.emplace_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begun[index]).count(),
        index);
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    const std::string name = "c" + std::to_string(index);
    const std::string problem = check(name, status);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << "case " << index << " (seed " << seed << "): " << problem
                    << "\n--- config ---\n"
                    << configs[index];
    } else if (fs::exists(dir_ / name / "out" / "summary.json")) {
      const auto summary = nlohmann::json::parse(read_text(dir_ / name / "out" / "summary.json"));
      ++statuses[summary["status"].get<std::string>()];
    }
    std::error_code ignored;
    fs::remove_all(dir_ / name, ignored);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << count << " configurations in " << seconds << " s; failures: " << failures;
  for (const auto& [status, n] : statuses) std::cout << "; " << status << ": " << n;
  std::sort(durations.rbegin(), durations.rend());
  std::cout << "\nslowest:";
  for (std::size_t i = 0; i < std::min<std::size_t>(5, durations.size()); ++i) {
    std::cout << " case " << durations[i].second << " " << durations[i].first << " s;";
  }
  std::cout << std::endl;
}

// The integration tier: a sample of 30 from another seed than the slow tier's, so that each run
// of the suite tries configurations the other has not.
TEST_F(RandomConfigs, ValidConfigurationsRunCleanly) {
  expect_runs_clean(static_cast<int>(env_number("ROTORBEAM_RANDOM_CONFIGS", 30)),
                    env_number("ROTORBEAM_RANDOM_SEED", 2026));
}

// The slow tier (scripts/test.sh --all, CI in Release): 500 cases of the fixed seed 163, 60
// under the sanitizers.
class RandomConfigsSlow : public RandomConfigs {};
TEST_F(RandomConfigsSlow, FiveHundredValidConfigurationsRunCleanly) {
  const bool sanitized = std::getenv("ROTORBEAM_SANITIZED") != nullptr;
  expect_runs_clean(static_cast<int>(env_number("ROTORBEAM_RANDOM_CONFIGS", sanitized ? 60 : 500)),
                    env_number("ROTORBEAM_RANDOM_SEED", 16'3));
}

// Found by the random configurations (seed 163, case 270): the blade element with BEM inflow
// and the full-circle NACA 0012 table reached α_e = 181.4° and the run failed ("outside the
// table's range [-180, 180] deg"), even with every other key at its default. Fixed in
// TablePolar::coefficients (an angle past ±180° of a full-circle table wraps into it).
TEST_F(RandomConfigs, RegressionTablePolarPastHalfTurn) {
  const std::string config = std::string(R"([aerodynamics]
model = "blade-element"
inflow = "bem"
polar = "table"
polar_file = ")") + ROTORBEAM_SOURCE_DIR +
                             R"(/data/polars/naca0012.csv"
[time]
end = 0.03
)";
  EXPECT_EQ(run_one(config), "");
}

// Found by the random configurations (seed 163, case 133): the linear polar's validation
// required only drag0, drag2 >= 0, so it accepted a drag1 for which C_D = c_d0 + c_d1 α +
// c_d2 α² is negative (here at α = -90°: 0.0078 - 0.0868·π/2 + 0.0148·(π/2)² < 0); the run then
// stopped with exit 1 ("BEMT ... no sign change of the residual") and no summary.json. Now the
// configuration refuses such a polar before anything is written.
TEST_F(RandomConfigs, RegressionLinearPolarNegativeDragIsRefused) {
  expect_bad_setting(run_config(kExamples + "assumed_modes.toml",
                                {"aerodynamics.model=\"blade-element\"",
                                 "aerodynamics.inflow=\"bem\"", "aerodynamics.drag0=0.0078",
                                 "aerodynamics.drag1=0.0868", "aerodynamics.drag2=0.0148"}),
                     {"aerodynamics.drag0, drag1, drag2", "negative"}, out());
}

// The generator covers every key of the table.
TEST(RandomConfigsGenerator, CoversEveryKey) {
  for (const ConfigKey& key : config_keys()) {
    EXPECT_TRUE(generators().count(key.key) != 0 || !key.allowed.empty() ||
                key.key == "control.mode")
        << key.key << " has no generator";
  }
}

}  // namespace
}  // namespace rotorbeam::testing
