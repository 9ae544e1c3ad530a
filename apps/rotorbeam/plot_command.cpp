// rotorbeam plot RUN_DIR [--out DIR]: the figures a person looks at first, drawn from the
// files `rotorbeam run` wrote (`python3 -m rotorbeam.plot run`: python/rotorbeam/plot/).

#include <fstream>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "rotorbeam/errors.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

struct PlotArguments {
  std::string run_directory;
  std::string out;
};

// A run's results: timeseries.csv with its header and at least the row at t = 0.
void check_run_directory(const std::filesystem::path& directory) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw InputError("\"" + directory.string() + "\" is not a directory; give the output " +
                     "directory of `rotorbeam run` (e.g. results/finite_difference)");
  }
  const std::filesystem::path series = directory / "timeseries.csv";
  std::ifstream file(series);
  std::string header, first_row;
  if (!file || !std::getline(file, header) || !std::getline(file, first_row) ||
      header.rfind("t,", 0) != 0) {
    throw InputError("\"" + directory.string() + "\" holds no run results (" +
                     (file ? "timeseries.csv has no rows" : "no timeseries.csv") +
                     "); give the output directory of `rotorbeam run`");
  }
}

}  // namespace

void plot_run(const std::filesystem::path& run_directory, const std::filesystem::path& out) {
  check_run_directory(run_directory);
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error) {
    throw InputError("--out \"" + out.string() + "\": cannot create the directory (" +
                     error.message() + ")");
  }
  run_python_module("rotorbeam.plot", {"run", run_directory.string(), out.string()}, "run figures",
                    run_directory);
  std::cout << "rotorbeam plot: figures in " << out.string() << '\n';
}

void add_plot_command(CLI::App& app) {
  auto arguments = std::make_shared<PlotArguments>();
  CLI::App* command = app.add_subcommand(
      "plot",
      "Draw a run's figures (speed, torque, height and climb rate, tip deflection, the beam "
      "field v(x, t)) as PNG");
  command
      ->add_option("run_directory", arguments->run_directory, "Output directory of `rotorbeam run`")
      ->required();
  command->add_option("--out", arguments->out,
                      "Where the PNGs go (default: RUN_DIRECTORY/figures)");
  command->callback([arguments] {
    const std::filesystem::path directory(arguments->run_directory);
    plot_run(directory, arguments->out.empty() ? directory / "figures"
                                               : std::filesystem::path(arguments->out));
  });
}

}  // namespace rotorbeam::cli
