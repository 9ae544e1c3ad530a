#include "rotorbeam/io/output_writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iterator>
#include <string>
#include <system_error>
#include <utility>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {

std::string system_error_text(int code) {
  return std::error_code(code, std::generic_category()).message();
}

// Writes the text that `format` makes of `args` to `file`. As with fprintf, a failed write
// shows in ferror(file) (fmt::print would throw instead).
template <typename... Args>
void write_to(std::FILE* file, fmt::format_string<Args...> format, Args&&... args) {
  fmt::memory_buffer text;
  fmt::format_to(std::back_inserter(text), format, std::forward<Args>(args)...);
  std::fwrite(text.data(), 1, text.size(), file);
}

// Creates `directory` and checks that a file can be written there.
void create_writable_directory(const std::filesystem::path& directory) {
  std::error_code error;
  if (std::filesystem::exists(directory, error) &&
      !std::filesystem::is_directory(directory, error)) {
    throw InputError("output directory \"" + directory.string() +
                     "\" is a file, not a directory; choose another with --out");
  }
  std::filesystem::create_directories(directory, error);
  if (error || !std::filesystem::is_directory(directory)) {
    throw InputError(
        "output directory \"" + directory.string() + "\" cannot be created" +
        (error ? " (" + error.message() + ")" : std::string(" (a file of that name exists)")) +
        "; choose another with --out");
  }
  // Try to write, rather than ask access(): that also catches a read-only file system, and
  // a root user whom access() always answers yes.
  const std::filesystem::path probe = directory / ".rotorbeam-write-test";
  const int descriptor = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) {
    throw InputError("output directory \"" + directory.string() + "\" is not writable (" +
                     system_error_text(errno) + "); choose another with --out");
  }
  ::close(descriptor);
  std::filesystem::remove(probe, error);
}

}  // namespace

void prepare_output_directory(const std::filesystem::path& directory, bool overwrite) {
  create_writable_directory(directory);
  std::error_code error;
  for (const char* name : {"summary.json", "timeseries.csv", "beam.csv"}) {
    if (!overwrite && std::filesystem::exists(directory / name)) {
      throw InputError("output directory \"" + directory.string() + "\" already holds results (" +
                       name + "); pass --overwrite to replace them, or choose another with --out");
    }
  }
  // Replacing: the old summary goes now, so that a run that dies without writing its own
  // never leaves the old summary beside the new rows.
  if (overwrite && std::filesystem::exists(directory / "summary.json", error) &&
      !std::filesystem::remove(directory / "summary.json", error)) {
    throw InputError("output directory \"" + directory.string() +
                     "\": cannot remove the old summary.json (" + error.message() + ")");
  }
}

void prepare_analysis_directory(const std::filesystem::path& directory,
                                const std::vector<std::string>& files, bool overwrite) {
  create_writable_directory(directory);
  for (const std::string& name : files) {
    std::error_code error;
    if (!std::filesystem::exists(directory / name, error)) continue;
    if (!overwrite) {
      throw InputError("output directory \"" + directory.string() + "\" already holds results (" +
                       name + "); pass --overwrite to replace them, or choose another with --out");
    }
    std::filesystem::remove(directory / name, error);
    if (error)
      throw InputError("cannot remove \"" + (directory / name).string() + "\": " + error.message());
  }
}

void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& value) {
  write_text_atomically(path,
                        value.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text, bool sync) {
  // Temporary file in the same folder, written, flushed to disk, then renamed over `path`:
  // a reader sees the old file or the new one, never a part.
  const std::filesystem::path temporary = path.string() + ".tmp";
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) {
    throw RunError("cannot write \"" + temporary.string() + "\" (" + system_error_text(errno) +
                   ")");
  }
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t count = ::write(descriptor, text.data() + written, text.size() - written);
    if (count < 0 && errno == EINTR) continue;
    if (count <= 0) {
      const int code = errno;
      ::close(descriptor);
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw RunError("writing \"" + temporary.string() + "\" failed (" + system_error_text(code) +
                     ")");
    }
    written += static_cast<std::size_t>(count);
  }
  const bool synced = !sync || ::fsync(descriptor) == 0;
  int code = errno;
  const bool closed = ::close(descriptor) == 0;
  if (synced && !closed) code = errno;
  if (!closed || !synced) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw RunError("writing \"" + temporary.string() + "\" failed (" + system_error_text(code) +
                   ")");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw RunError("cannot rename \"" + temporary.string() + "\" to \"" + path.string() +
                   "\": " + error.message());
  }
}

CsvRecorder::CsvRecorder(const std::filesystem::path& directory, const Dynamics& dynamics)
    : dynamics_(dynamics),
      drive_(dynamic_cast<const PrescribedHub*>(&dynamics)),
      stations_(dynamics.output_stations()) {
  if (drive_ != nullptr) {
    drive_workspace_ = drive_->make_workspace();
    drive_derivative_.resize(drive_->num_states());
  }
  timeseries_.reset(std::fopen((directory / "timeseries.csv").c_str(), "w"));
  beam_.reset(std::fopen((directory / "beam.csv").c_str(), "w"));
  if (!timeseries_ || !beam_) {
    throw InputError("cannot create the result files in \"" + directory.string() + "\" (" +
                     system_error_text(errno) + "); choose another directory with --out");
  }
  std::fputs(drive_ != nullptr
                 ? "t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity,drive_torque\n"
                 : "t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity\n",
             timeseries_.get());
  std::fputs("t", beam_.get());
  for (Eigen::Index i = 0; i < stations_.size(); ++i)
    write_to(beam_.get(), ",{:.10g}", stations_[i]);
  std::fputc('\n', beam_.get());
  std::fflush(timeseries_.get());
  std::fflush(beam_.get());
}

void CsvRecorder::record(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                         const Eigen::Ref<const Eigen::VectorXd>& input) {
  const double length = dynamics_.parameters().length;
  write_to(
      timeseries_.get(), "{:.10g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}",
      time, state[state_index::kHeight], state[state_index::kClimbRate], state[state_index::kAngle],
      state[state_index::kAngularVelocity], input[input_index::kForce], input[input_index::kTorque],
      dynamics_.deflection(state, length), dynamics_.deflection_rate(state, length));
  if (drive_ != nullptr) {
    write_to(timeseries_.get(), ",{:.17g}",
             drive_->drive_torque(time, state, input, drive_derivative_, *drive_workspace_));
  }
  std::fputc('\n', timeseries_.get());
  write_to(beam_.get(), "{:.10g}", time);
  for (Eigen::Index i = 0; i < stations_.size(); ++i) {
    write_to(beam_.get(), ",{:.12g}", dynamics_.deflection(state, stations_[i]));
  }
  std::fputc('\n', beam_.get());
  // Flushed row by row, so that a run that stops (or is killed) keeps every row; a failed
  // write (disk full) stops the run rather than leaving a silently truncated file.
  if (std::fflush(timeseries_.get()) != 0 || std::fflush(beam_.get()) != 0 ||
      std::ferror(timeseries_.get()) != 0 || std::ferror(beam_.get()) != 0) {
    throw RunError("writing the result files at t = " + fmt::format("{:f}", time) + " s failed (" +
                   system_error_text(errno) + ")");
  }
  ++rows_;
}

}  // namespace rotorbeam
