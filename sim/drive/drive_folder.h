#pragma once
// The crash-safe writer of a drive folder (EuRoC/ASL layout, ARCHITECTURE.md s5).
//
// Every file goes to a temporary name, is fsync'd and renamed (WriteFileAtomic); after each
// file a line "<sha256> <relative path>" is appended to `progress.log` and fsync'd, so the log
// never names a file that is not complete; checkpoint lines carry the state a resumed run
// continues from. `manifest.json` (config echo, seeds, versions and
// the sha256 of every file, sorted by path) is written last, atomically: a folder without it
// is an incomplete drive. Resuming replays the log, re-hashes each file it names and keeps
// those that still match, so a resumed drive ends with exactly the manifest an uninterrupted
// run would have written. The manifest holds no wall-clock times for the same reason.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace semnav::sim {

inline constexpr std::string_view kManifestName = "manifest.json";
inline constexpr std::string_view kProgressLogName = "progress.log";

/// What opening a drive folder found.
struct DriveFolderState {
  bool complete = false;        // manifest.json exists
  int files_kept = 0;           // verified files from an earlier run (resume)
  int files_dropped = 0;        // logged files that were missing or changed (rewritten)
};

class DriveFolderWriter {
 public:
  /// Opens `root` for writing. A missing or empty folder starts fresh. An existing drive
  /// needs `resume`: then the progress log is replayed (see above); without it the folder
  /// is refused with InputError so nothing is overwritten by accident.
  DriveFolderWriter(std::filesystem::path root, bool resume);

  const DriveFolderState& state() const { return state_; }
  const std::filesystem::path& root() const { return root_; }

  /// Whether `relative_path` was already written (and verified) by an earlier run.
  bool HasFile(const std::string& relative_path) const;

  /// Writes one file atomically, hashes it and logs it. `relative_path` uses '/' and must
  /// stay inside the folder. Rewriting a path replaces its hash.
  void WriteFile(const std::string& relative_path, std::string_view bytes);

  /// Writes manifest.json last: `fields` (config echo, seeds, versions, ...) plus "files":
  /// {path: sha256} of every file written or kept. Fails if the drive is already complete.
  void Finish(nlohmann::json fields);

  /// Appends "checkpoint <key> <value>" to the progress log: state a resumed run needs to
  /// continue exactly (e.g. auto-exposure after a frame), logged after the files it belongs
  /// to. `key` is non-empty without spaces or newlines; `value` has no newline.
  void Checkpoint(const std::string& key, const std::string& value);
  /// The last value logged for `key` (by this or an earlier run), or nullopt.
  std::optional<std::string> CheckpointValue(const std::string& key) const;

  /// sha256 of each file so far, by relative path.
  const std::map<std::string, std::string>& files() const { return files_; }

 private:
  void AppendToLog(const std::string& line);

  std::filesystem::path root_;
  DriveFolderState state_;
  std::map<std::string, std::string> files_;
  std::map<std::string, std::string> checkpoints_;
};

}  // namespace semnav::sim
