#pragma once
// The subcommands of the `rotorbeam` tool. Each adds itself to the CLI11 application; its
// callback calls the library and may throw rotorbeam::InputError (exit status 2) or
// rotorbeam::RunError (exit status 1), which main() turns into a one-line message.

#include <CLI/CLI.hpp>
#include <filesystem>

namespace rotorbeam::cli {

void add_run_command(CLI::App& app);        ///< run_command.cpp:   one simulation
void add_modes_command(CLI::App& app);      ///< modes_command.cpp: natural frequencies
void add_care_command(CLI::App& app);       ///< care_command.cpp:  a Riccati problem from JSON
void add_paper_command(CLI::App& app);      ///< paper_command.cpp: the paper's study
void add_campbell_command(CLI::App& app);   ///< campbell_command.cpp: Campbell diagram
void add_linearize_command(CLI::App& app);  ///< linearize_command.cpp: stability about trim
void add_plot_command(CLI::App& app);       ///< plot_command.cpp: the figures of a run
void add_init_command(CLI::App& app);       ///< init_command.cpp: a commented configuration

/// Draws the figures of the run in `run_directory` into `out` (plot_command.cpp): InputError
/// if the directory holds no run (timeseries.csv), RunError if the drawing fails.
void plot_run(const std::filesystem::path& run_directory, const std::filesystem::path& out);
void add_sweep_command(CLI::App& app);    ///< sweep_command.cpp: sweep, sweep-report
void add_hover_command(CLI::App& app);    ///< hover_command.cpp: hover performance
void add_compare_command(CLI::App& app);  ///< compare_command.cpp: compare-controllers

}  // namespace rotorbeam::cli
