// A reduced paper study (short, coarse) end to end through the built tool: every
// expected file exists and is well formed, the numbers in report.md are those of the
// per-case summaries, and the hover speeds equal the closed form of docs/model.md (D17).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/study/paper_study.hpp"

namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream stream(row);
  std::string cell;
  std::getline(stream, cell, '|');  // before the first bar
  while (std::getline(stream, cell, '|')) {
    const auto begin = cell.find_first_not_of(' ');
    const auto end = cell.find_last_not_of(' ');
    cells.push_back(begin == std::string::npos ? "" : cell.substr(begin, end - begin + 1));
  }
  if (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

std::string strip_unit(const std::string& header) { return header.substr(0, header.find(" [")); }

std::string format4(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

class ReducedPaperStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = fs::temp_directory_path() / ("rotorbeam_paper_test_" + std::to_string(::getpid()));
    fs::remove_all(directory_);
    const std::string command = std::string(ROTORBEAM_CLI) + " paper --out " + directory_.string() +
                                " --end 0.1 --nodes 7 --jobs 2 > " +
                                (directory_.string() + ".log") + " 2>&1";
    exit_status_ = std::system(command.c_str());
  }
  static void TearDownTestSuite() {
    fs::remove_all(directory_);
    fs::remove(directory_.string() + ".log");
  }
  static fs::path directory_;
  static int exit_status_;
};
fs::path ReducedPaperStudy::directory_;
int ReducedPaperStudy::exit_status_ = -1;

TEST_F(ReducedPaperStudy, WritesEveryExpectedFileWellFormed) {
  ASSERT_EQ(exit_status_, 0) << read_file(directory_.string() + ".log");
  const nlohmann::json study = nlohmann::json::parse(read_file(directory_ / "study.json"));
  ASSERT_EQ(study["cases"].size(), 24u);
  for (const auto& c : study["cases"]) {
    const fs::path dir = directory_ / c["dir"].get<std::string>();
    const std::string series = read_file(dir / "timeseries.csv");
    EXPECT_EQ(series.substr(0, series.find('\n')),
              "t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity");
    EXPECT_GT(std::count(series.begin(), series.end(), '\n'), 50) << dir;
    const std::string beam = read_file(dir / "beam.csv");
    const std::string header = beam.substr(0, beam.find('\n'));
    EXPECT_EQ(header.substr(0, 4), "t,0,");
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), 7) << "7 stations for --nodes 7";
    const nlohmann::json summary = nlohmann::json::parse(read_file(dir / "summary.json"));
    for (const char* key : {"status", "parameters", "derived", "final_state",
                            "max_tip_deflection_over_length", "steps", "wall_time", "controller"}) {
      EXPECT_TRUE(summary.contains(key)) << key << " in " << dir;
    }
    EXPECT_EQ(summary["status"], "ok");
  }
  for (const char* figure :
       {"fig2_speed_alpha1", "fig3_height_alpha1", "fig4_speed_alpha5", "fig5_height_alpha5",
        "fig6_beam_fd", "fig7_tip_alpha1", "fig8_tip_alpha5", "fig_torque", "fig_weighting"}) {
    const std::string png = read_file(directory_ / "figures" / (std::string(figure) + ".png"));
    ASSERT_GT(png.size(), 8u) << figure;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << figure;
  }
}

// Every case row of every table in report.md, against the case's own summary.json.
TEST_F(ReducedPaperStudy, ReportNumbersAreThoseOfThePerCaseSummaries) {
  ASSERT_EQ(exit_status_, 0);
  std::map<std::string, nlohmann::json> summaries;
  const nlohmann::json study = nlohmann::json::parse(read_file(directory_ / "study.json"));
  for (const auto& c : study["cases"]) {
    summaries[c["id"]] =
        nlohmann::json::parse(read_file(directory_ / c["dir"].get<std::string>() / "summary.json"));
  }
  const auto expected = [](const nlohmann::json& s,
                           const std::string& column) -> std::optional<double> {
    if (column == "final_speed") return s["final_state"]["thetadot"].get<double>();
    if (column == "final_height") return s["final_state"]["h"].get<double>();
    if (column == "final_climb_rate") return s["final_state"]["hdot"].get<double>();
    if (column == "peak_torque") return s["controller"]["max_abs_torque"].get<double>();
    if (column == "max_tip_over_length") return s["max_tip_deflection_over_length"].get<double>();
    if (column == "wall_time") return s["wall_time"].get<double>();
    return std::nullopt;
  };
  std::stringstream report(read_file(directory_ / "report.md"));
  std::string line;
  std::vector<std::string> header;
  int compared = 0;
  while (std::getline(report, line)) {
    if (line.rfind("| case |", 0) == 0) {
      header = split_cells(line);
      continue;
    }
    if (line.rfind("|", 0) != 0) {
      header.clear();
      continue;
    }
    const std::vector<std::string> cells = split_cells(line);
    if (header.empty() || cells.empty() || summaries.count(cells[0]) == 0) continue;
    for (std::size_t k = 1; k < cells.size() && k < header.size(); ++k) {
      if (const auto value = expected(summaries[cells[0]], strip_unit(header[k]))) {
        EXPECT_EQ(cells[k], format4(*value)) << cells[0] << " " << header[k];
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 24 * 5);
}

// docs/model.md (D17): ∫ℓ dx = m g at steady spin, ℓ = ½ ρ_f c (r+x)² ω² C_L, C_L = 2πα:
//   ω_hover = √(m g / (½ ρ_f c C_L ((r+L)³ − r³)/3)).
TEST_F(ReducedPaperStudy, HoverSpeedsEqualTheClosedForm) {
  ASSERT_EQ(exit_status_, 0);
  const nlohmann::json study = nlohmann::json::parse(read_file(directory_ / "study.json"));
  const std::string report = read_file(directory_ / "report.md");
  for (double alpha_deg : {1.0, 5.0}) {
    const double alpha = alpha_deg * std::numbers::pi / 180.0;
    const double rho_a = 7860.0 * 9.75e-5, mass = 1.0 + rho_a * 1.0;
    const double lift_per_omega2 = 0.5 * 1.184 * 0.025 * 2 * std::numbers::pi * alpha *
                                   (std::pow(1.1, 3) - std::pow(0.1, 3)) / 3.0;
    const double closed_form = std::sqrt(mass * 9.81 / lift_per_omega2);
    const double reported =
        study["hover_angular_velocity"][alpha_deg == 1.0 ? "1" : "5"].get<double>();
    EXPECT_NEAR(reported / closed_form, 1.0, 1e-12) << alpha_deg;
    EXPECT_NE(report.find("| " + format4(alpha_deg) + " | " + format4(closed_form) + " |"),
              std::string::npos)
        << "hover row for alpha = " << alpha_deg;
  }
}

// A study already in the directory is not replaced without --overwrite (as `rotorbeam run`).
TEST(PaperStudy, ExistingStudyNeedsOverwrite) {
  const fs::path directory =
      fs::temp_directory_path() / ("rotorbeam_paper_overwrite_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  const fs::path log = directory.string() + ".log";
  const auto paper = [&](const std::string& extra) {
    const std::string command = std::string(ROTORBEAM_CLI) + " paper --out " + directory.string() +
                                " --nodes 5 --jobs 2 --no-variants --no-report " + extra + " > " +
                                log.string() + " 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  };
  ASSERT_EQ(paper("--end 0.01"), 0) << read_file(log);
  const std::string study = read_file(directory / "study.json");

  EXPECT_EQ(paper("--end 0.01"), 2) << read_file(log);
  const std::string error = read_file(log);
  EXPECT_EQ(error.rfind("rotorbeam: error: ", 0), 0u) << error;
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  EXPECT_NE(error.find("already holds a study (study.json)"), std::string::npos) << error;
  EXPECT_NE(error.find("--overwrite"), std::string::npos) << error;
  EXPECT_EQ(read_file(directory / "study.json"), study) << "the earlier study must stay as it was";

  // Cases without a study.json (a study that died) are kept too.
  fs::remove(directory / "study.json");
  EXPECT_EQ(paper("--end 0.01"), 2) << read_file(log);
  EXPECT_NE(read_file(log).find("(cases/)"), std::string::npos) << read_file(log);

  std::ofstream(directory / "report.md") << "an old report\n";
  ASSERT_EQ(paper("--overwrite --end 0.02"), 0) << read_file(log);
  EXPECT_FALSE(fs::exists(directory / "report.md"))
      << "an old report must not stay beside a new study";
  const nlohmann::json replaced = nlohmann::json::parse(read_file(directory / "study.json"));
  EXPECT_EQ(replaced["settings"]["end"].get<double>(), 0.02);
  fs::remove_all(directory);
  fs::remove(log);
}

int run_command(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// `paper --model physical`: every case on the physical model (stiffening, blade elements,
// BEMT with tip loss, one blade), recorded in study.json and every summary.json; its report
// states that model's caveats, not the paper's; scripts/compare_studies.py compares it with the
// paper's model, and the steady climb rate's sign agrees with the hover speed.
// Twelve cases on the physical model with its report: the slow tier.
TEST(PaperStudySlow, PhysicalModelRunsReportsAndCompares) {
  const fs::path root =
      fs::temp_directory_path() / ("rotorbeam_paper_physical_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path log = root.string() + ".log";
  const std::string common = " --end 0.02 --nodes 5 --jobs 2 --no-variants";
  const std::string cli = ROTORBEAM_CLI;
  ASSERT_EQ(run_command(cli + " paper --out " + (root / "paper").string() + common, log), 0)
      << read_file(log);
  ASSERT_EQ(
      run_command(cli + " paper --model physical --out " + (root / "physical").string() + common,
                  log),
      0)
      << read_file(log);

  const nlohmann::json paper = nlohmann::json::parse(read_file(root / "paper" / "study.json"));
  const nlohmann::json physical =
      nlohmann::json::parse(read_file(root / "physical" / "study.json"));
  EXPECT_EQ(paper["settings"]["model"], "paper");
  EXPECT_EQ(physical["settings"]["model"], "physical");
  EXPECT_EQ(physical["settings"]["centrifugal_stiffening"], true);
  ASSERT_EQ(physical["cases"].size(), 12u);
  for (const auto& c : physical["cases"]) {
    const nlohmann::json summary = nlohmann::json::parse(
        read_file(root / "physical" / c["dir"].get<std::string>() / "summary.json"));
    const nlohmann::json& p = summary["parameters"];
    EXPECT_EQ(p["aerodynamics"]["model"], "blade-element") << c["id"];
    EXPECT_EQ(p["aerodynamics"]["inflow"], "bem") << c["id"];
    EXPECT_EQ(p["aerodynamics"]["tip_loss"], true) << c["id"];
    EXPECT_EQ(p["rotor"]["blades"], 1) << c["id"];
    EXPECT_EQ(p["beam"]["centrifugal_stiffening"], true) << c["id"];
    // Two root finds of the same balance: ω_d above the hover speed (bisection in ω) climbs
    // steadily (Brent in V_c), below it sinks.
    const double hover =
        physical["hover_angular_velocity"][c["alpha_deg"].get<double>() == 1.0 ? "1" : "5"]
            .get<double>();
    const nlohmann::json& steady = c["metrics"]["steady_climb_rate"];
    ASSERT_TRUE(steady.is_number()) << c["id"];
    EXPECT_EQ(steady.get<double>() > 0.0, c["omega_ref"].get<double>() > hover) << c["id"];
  }
  for (const auto& c : paper["cases"]) {
    const nlohmann::json summary = nlohmann::json::parse(
        read_file(root / "paper" / c["dir"].get<std::string>() / "summary.json"));
    EXPECT_EQ(summary["parameters"]["aerodynamics"]["model"], "flat-plate") << c["id"];
    EXPECT_EQ(summary["parameters"]["beam"]["centrifugal_stiffening"], false) << c["id"];
  }

  // The caveats follow the model that ran.
  const std::string paper_report = read_file(root / "paper" / "report.md");
  const std::string physical_report = read_file(root / "physical" / "report.md");
  EXPECT_NE(paper_report.find("no centrifugal stiffening"), std::string::npos);
  EXPECT_NE(paper_report.find("Flat-plate aerodynamics"), std::string::npos);
  EXPECT_EQ(physical_report.find("no centrifugal stiffening"), std::string::npos);
  EXPECT_EQ(physical_report.find("Flat-plate aerodynamics"), std::string::npos);
  EXPECT_NE(physical_report.find("Quasi-steady blade elements"), std::string::npos);

  const std::string script = std::string(ROTORBEAM_SOURCE_DIR) + "/scripts/compare_studies.py";
  ASSERT_EQ(run_command("/usr/bin/python3 " + script + " " + (root / "paper").string() + " " +
                            (root / "physical").string(),
                        log),
            0)
      << read_file(log);
  const std::string comparison = read_file(root / "physical" / "physical.md");
  const nlohmann::json numbers =
      nlohmann::json::parse(read_file(root / "physical" / "comparison_numbers.json"));
  int rows = 0;
  for (const auto& c : physical["cases"]) {
    const std::string id = c["id"];
    const auto& printed = numbers["printed"]["cases"][id];
    // The numbers are study.json's, printed with %.4g.
    EXPECT_EQ(printed["physical"]["final_speed_error_pct"],
              format4(c["metrics"]["final_speed_error_pct"].get<double>()))
        << id;
    EXPECT_EQ(printed["physical"]["max_tip_over_length"],
              format4(c["metrics"]["max_tip_over_length"].get<double>()))
        << id;
    EXPECT_EQ(printed["physical"]["steady_climb_rate"],
              format4(c["metrics"]["steady_climb_rate"].get<double>()))
        << id;
    const std::string row = "| " + id + " | " +
                            printed["paper"]["max_tip_over_length"].get<std::string>() + " | " +
                            printed["physical"]["max_tip_over_length"].get<std::string>() + " |";
    rows += comparison.find(row) != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(rows, 12) << comparison;
  EXPECT_NE(comparison.find("| iv |"), std::string::npos) << comparison;
  for (const char* figure : {"compare_climb_alpha1.png", "compare_climb_alpha5.png"}) {
    const std::string png = read_file(root / "physical" / "figures" / figure);
    ASSERT_GT(png.size(), 8u) << figure;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << figure;
  }
  // The first study must be the paper's model.
  EXPECT_EQ(run_command("/usr/bin/python3 " + script + " " + (root / "physical").string() + " " +
                            (root / "paper").string(),
                        log),
            2);
  fs::remove_all(root);
  fs::remove(log);
}

// --model takes the three names; --stiffening is --model stiffened and contradicts the others.
TEST(PaperStudy, ModelOptionIsCheckedAndStiffeningStillWorks) {
  const fs::path root =
      fs::temp_directory_path() / ("rotorbeam_paper_model_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path log = root.string() + ".log";
  const std::string cli = ROTORBEAM_CLI;
  const std::string common = " --end 0.01 --nodes 5 --jobs 2 --no-variants --no-report";
  EXPECT_EQ(run_command(cli + " paper --model bogus --out " + root.string() + common, log), 2);
  EXPECT_NE(read_file(log).find("\"paper\", \"stiffened\", \"physical\""), std::string::npos)
      << read_file(log);
  EXPECT_EQ(run_command(
                cli + " paper --stiffening --model physical --out " + root.string() + common, log),
            2);
  EXPECT_FALSE(fs::exists(root / "study.json"));
  ASSERT_EQ(run_command(cli + " paper --stiffening --out " + root.string() + common, log), 0)
      << read_file(log);
  const nlohmann::json study = nlohmann::json::parse(read_file(root / "study.json"));
  EXPECT_EQ(study["settings"]["model"], "stiffened");
  EXPECT_EQ(study["settings"]["centrifugal_stiffening"], true);
  EXPECT_EQ(study["settings"]["parameters"]["aerodynamics"]["model"], "flat-plate");
  fs::remove_all(root);
  fs::remove(log);
}

// An exception inside a worker thread reaches the caller (it used to std::terminate).
TEST(PaperStudy, ExceptionInAWorkerIsRethrown) {
  const fs::path directory =
      fs::temp_directory_path() / ("rotorbeam_paper_throw_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  rotorbeam::PaperStudyOptions options;
  options.end = 0.01;
  options.nodes = 5;
  options.jobs = 2;
  options.variants = false;
  const auto failing_display = [](const std::vector<rotorbeam::CaseProgress>&) {
    throw rotorbeam::RunError("the display failed");
  };
  EXPECT_THROW(rotorbeam::run_paper_study(options, directory, failing_display),
               rotorbeam::RunError);
  EXPECT_FALSE(fs::exists(directory / "study.json"));
  fs::remove_all(directory);
}

}  // namespace
