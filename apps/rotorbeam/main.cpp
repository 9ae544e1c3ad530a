// rotorbeam: command-line front end. It parses arguments and hands over to the library;
// exit status 0 = success, 1 = the run failed, 2 = bad input (README, "Exit status").

#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/study/build_info.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "rotorbeam: flexible rotor blades on a spinning, climbing hub: blade-element/BEMT or the "
      "paper's flat-plate air loads, finite-difference and assumed-mode beams, fixed-step and "
      "error-controlled integrators, SDRE and PD control, linear analyses and sweeps."};
  app.require_subcommand(1);
  rotorbeam::cli::add_run_command(app);
  rotorbeam::cli::add_modes_command(app);
  rotorbeam::cli::add_care_command(app);
  rotorbeam::cli::add_paper_command(app);
  rotorbeam::cli::add_campbell_command(app);
  rotorbeam::cli::add_linearize_command(app);
  rotorbeam::cli::add_plot_command(app);
  rotorbeam::cli::add_init_command(app);
  std::string version = rotorbeam::version_text(rotorbeam::build_info());
  version.pop_back();  // CLI11 ends the text with a newline
  app.set_version_flag("--version", version, "Version, git commit, compiler, LAPACK and SLICOT");
  rotorbeam::cli::add_sweep_command(app);
  rotorbeam::cli::add_hover_command(app);
  rotorbeam::cli::add_compare_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const rotorbeam::InputError& e) {
    std::cerr << "rotorbeam: error: " << e.what() << '\n';
    return 2;
  } catch (const rotorbeam::RunError& e) {
    std::cerr << "rotorbeam: run failed: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rotorbeam: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
