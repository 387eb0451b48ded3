#include "sim/drive/drive_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "nav/core/errors.h"
#include "nav/core/file_io.h"
#include "nav/core/sha256.h"

namespace semnav::sim {
namespace {

constexpr std::size_t kMaxDriveFileBytes = std::size_t{1} << 30;
constexpr std::string_view kCheckpointPrefix = "checkpoint ";

bool SafeRelativePath(const std::string& p) {
  if (p.empty() || p.front() == '/' || p.find('\\') != std::string::npos) return false;
  std::istringstream parts(p);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty() || part == "." || part == "..") return false;
  }
  return true;
}

}  // namespace

DriveFolderWriter::DriveFolderWriter(std::filesystem::path root, bool resume)
    : root_(std::move(root)) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(root_, ec);
  if (exists && !std::filesystem::is_directory(root_, ec)) {
    throw InputError(root_.string() + ": exists and is not a folder");
  }
  const bool empty = !exists || std::filesystem::is_empty(root_, ec);
  if (!empty && !resume) {
    throw InputError(root_.string() + ": folder exists and is not empty (use --resume)");
  }
  std::filesystem::create_directories(root_, ec);
  if (ec) throw InputError(root_.string() + ": cannot create folder: " + ec.message());
  state_.complete = std::filesystem::exists(root_ / kManifestName);
  if (empty) return;

  std::string log;
  if (std::filesystem::exists(root_ / kProgressLogName)) {
    log = ReadFileCapped(root_ / kProgressLogName, kMaxDriveFileBytes);
  }
  std::size_t start = 0;
  // Only newline-terminated lines count: a line cut short by a crash names no finished file.
  for (std::size_t end; (end = log.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string line = log.substr(start, end - start);
    if (line.starts_with(kCheckpointPrefix)) {
      const std::size_t space = line.find(' ', kCheckpointPrefix.size());
      if (space != std::string::npos) {
        checkpoints_[line.substr(kCheckpointPrefix.size(), space - kCheckpointPrefix.size())] =
            line.substr(space + 1);
      }
      continue;
    }
    if (line.size() < 66 || line[64] != ' ') continue;
    const std::string hash = line.substr(0, 64);
    const std::string path = line.substr(65);
    if (!SafeRelativePath(path)) continue;
    std::string bytes;
    try {
      bytes = ReadFileCapped(root_ / path, kMaxDriveFileBytes);
    } catch (const InputError&) {
      ++state_.files_dropped;
      files_.erase(path);
      continue;
    }
    if (Sha256Hex(bytes) == hash) {
      if (!files_.count(path)) ++state_.files_kept;
      files_[path] = hash;
    } else {
      ++state_.files_dropped;
      files_.erase(path);
    }
  }
}

bool DriveFolderWriter::HasFile(const std::string& relative_path) const {
  return files_.count(relative_path) > 0;
}

void DriveFolderWriter::AppendToLog(const std::string& line) {
  const auto path = root_ / kProgressLogName;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path.string() + ": cannot open: " + std::strerror(errno));
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  const int sync = ::fsync(fd);
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size()) || sync != 0) {
    throw InputError(path.string() + ": append failed: " + std::strerror(errno));
  }
}

void DriveFolderWriter::WriteFile(const std::string& relative_path, std::string_view bytes) {
  if (!SafeRelativePath(relative_path) || relative_path == kManifestName ||
      relative_path == kProgressLogName) {
    throw InternalError("drive file path '" + relative_path + "' is not allowed");
  }
  const std::string hash = Sha256Hex(bytes);
  WriteFileAtomic(root_ / relative_path, bytes);
  AppendToLog(hash + " " + relative_path);
  files_[relative_path] = hash;
}

void DriveFolderWriter::Checkpoint(const std::string& key, const std::string& value) {
  if (key.empty() || key.find_first_of(" \n\r") != std::string::npos ||
      value.find_first_of("\n\r") != std::string::npos) {
    throw InternalError("bad checkpoint key '" + key + "'");
  }
  AppendToLog(std::string(kCheckpointPrefix) + key + " " + value);
  checkpoints_[key] = value;
}

std::optional<std::string> DriveFolderWriter::CheckpointValue(const std::string& key) const {
  const auto it = checkpoints_.find(key);
  if (it == checkpoints_.end()) return std::nullopt;
  return it->second;
}

void DriveFolderWriter::Finish(nlohmann::json fields) {
  if (state_.complete) throw InputError(root_.string() + ": drive is already complete");
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [path, hash] : files_) files[path] = hash;
  fields["files"] = files;
  WriteFileAtomic(root_ / kManifestName, fields.dump(2) + "\n");
  state_.complete = true;
}

}  // namespace semnav::sim
