#pragma once
/// @file Output folders written atomically: files go to a staging folder that is renamed into
/// place by commit(); a run that fails leaves nothing half-written.

#include <filesystem>
#include <string>
#include <vector>

namespace flexgrip::app {

/// Writes `content` to `path`, whole. Throws IoError naming `shown` (the path the user will
/// find, when `path` is in a scratch folder) and the system's reason ("No space left on device").
void write_whole_file(const std::filesystem::path& path, const std::string& content, const std::filesystem::path& shown);

/// Removes the scratch, staging and set-aside folders (".NAME.run-PID", ".NAME.partial-PID",
/// ".NAME.old-PID") that commands writing NAME left in `parent` when they were killed: those whose
/// process no longer exists. A live process's folders are kept.
void remove_stale_scratch(const std::filesystem::path& parent, const std::string& name);

/// A command's --out folder: files are staged next to it and moved in by commit().
class OutputDir {
 public:
  /// @param target  the folder the user asked for; created on commit, files in it replaced
  explicit OutputDir(std::filesystem::path target);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Writes `name` (relative path) into the staging folder; throws IoError.
  void write(const std::string& name, const std::string& content);
  /// The staged path of `name` (its folder created) for a writer that takes a path (a plot);
  /// committed like write()'s files.
  [[nodiscard]] std::filesystem::path stage(const std::string& name);
  /// Moves every staged file into the target folder. Throws IoError.
  void commit();
  [[nodiscard]] const std::vector<std::string>& files() const { return files_; }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::vector<std::string> files_;
  bool committed_ = false;
};

}  // namespace flexgrip::app
