// The run configuration: parsed and validated by config/ (the CLI's code, so the same checks
// and messages), held by Python as an opaque object.
#include "bindings.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/config/config_template.hpp"

namespace rotorbeam::python {

void bind_config(py::module_& m) {
  py::class_<RunConfig>(m, "RunConfig",
                        "A validated run configuration (config/config.hpp); see rotorbeam.Config")
      .def_readonly("name", &RunConfig::name)
      .def_readonly("warnings", &RunConfig::warnings)
      .def(
          "to_json", [](const RunConfig& config) { return to_python(config.to_json()); },
          "Every value in use, defaults included, as a dict of sections");

  m.def(
      "parse_config",
      [](const py::bytes& text, const std::string& source_name,
         const std::vector<std::string>& overrides, const std::string& name) {
        RunConfig config = parse_run_config(std::string(text), source_name, overrides);
        config.name = name;
        return config;
      },
      py::arg("text"), py::arg("source_name"), py::arg("overrides"), py::arg("name"),
      "parse_run_config: TOML text with overrides section.key=value; ConfigError naming the key");
  m.def(
      "load_config",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return load_run_config(path, overrides);
      },
      py::arg("path"), py::arg("overrides"), "load_run_config: a TOML file with overrides");
  m.def("known_config_keys", &known_config_keys, "Every valid key, section.key");
  m.def(
      "preset_settings",
      [](const std::string& name) { return preset_settings(find_config_preset(name)); },
      py::arg("name"), "The overrides section.key=value of a preset (config_template.hpp)");
  m.def(
      "preset_names",
      [] {
        std::vector<std::string> names;
        for (const ConfigPreset& preset : config_presets()) names.push_back(preset.name);
        return names;
      },
      "The names of the presets");
}

}  // namespace rotorbeam::python
