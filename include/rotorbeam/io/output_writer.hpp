#pragma once
// Result files of a run: timeseries.csv, beam.csv (rows flushed as written, so a run that
// stops keeps them) and summary.json (written atomically: temporary file, then rename).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/model/prescribed_hub.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace rotorbeam {

/// Creates `directory` if needed and checks that a file can be created in it (InputError
/// if not). If it already holds results (summary.json, timeseries.csv or beam.csv):
/// InputError unless `overwrite`; with `overwrite`, the old summary.json is removed at once.
void prepare_output_directory(const std::filesystem::path& directory, bool overwrite);

/// Creates `directory` if needed for an analysis that writes `files` there. If one of them
/// exists: InputError unless `overwrite`; with `overwrite` they are removed at once (other
/// files in the directory stay: they are not the command's).
void prepare_analysis_directory(const std::filesystem::path& directory,
                                const std::vector<std::string>& files, bool overwrite);

/// Writes `value` to `path` through a temporary file in the same folder, fsync and a rename,
/// so a reader finds the old file or the new one, never a part; RunError if it fails.
void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& value);
/// The same for any text. `sync` false: no fsync (a killed process still loses nothing, the
/// kernel writes its page cache; only a crash of the machine can leave the file empty).
void write_text_atomically(const std::filesystem::path& path, const std::string& text,
                           bool sync = true);

/// timeseries.csv: t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity, and with
/// a prescribed hub drive_torque, the torque the drive supplies [N·m] (docs/model.md (D92)).
/// beam.csv: t, then v(x) at each output station; the header row gives the stations [m].
class CsvRecorder final : public Recorder {
 public:
  /// InputError if the files cannot be created. `dynamics` a PrescribedHub: the drive_torque
  /// column too.
  CsvRecorder(const std::filesystem::path& directory, const Dynamics& dynamics);
  /// Writes and flushes one row to each file; RunError if writing fails (e.g. disk full).
  void record(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
              const Eigen::Ref<const Eigen::VectorXd>& input) override;
  long rows_written() const { return rows_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  const Dynamics& dynamics_;
  const PrescribedHub* drive_ = nullptr;  ///< a prescribed hub's, for drive_torque
  std::unique_ptr<DynamicsWorkspace> drive_workspace_;
  Eigen::VectorXd drive_derivative_;  ///< ẋ, the drive torque's by-product
  Eigen::VectorXd stations_;
  std::unique_ptr<std::FILE, FileCloser> timeseries_;
  std::unique_ptr<std::FILE, FileCloser> beam_;
  long rows_ = 0;
};

}  // namespace rotorbeam
