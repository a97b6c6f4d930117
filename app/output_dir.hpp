#pragma once
/// @file Every file flexgrip writes goes through here: single files replaced atomically (a
/// temporary beside the target, flushed to disk, renamed over it), output folders staged next to
/// their target and moved in by commit(). A write that fails — a full disk, a file-size limit, a
/// killed process — leaves what the user had as it was, and nothing half-written.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexgrip::app {

/// Whether a written file is flushed to disk before it is renamed into place.
enum class Sync {
  to_disk,  ///< fsync first: the file replaces one the user has (a study, a figure)
  staged,   ///< no fsync: the file is in a staging folder that is itself renamed into place
};

/// Writes `content` to `path` atomically: to a temporary in the same folder (flushed with fsync
/// unless `sync` says staged), then renamed over `path`. On failure the temporary is removed,
/// `path` keeps its old content, and IoError names `shown` (the path the user will find, when
/// `path` is in a scratch folder; `path` itself when empty) and the system's reason ("No space
/// left on device").
void write_whole_file(const std::filesystem::path& path, const std::string& content, const std::filesystem::path& shown = {},
                      Sync sync = Sync::to_disk);

/// The same for a writer that takes a file name (a PNG, a plot): `write` writes the temporary it
/// is given, which is then flushed to disk and renamed over `path`. A `write` that throws, or a
/// temporary that is missing or empty afterwards, leaves `path` as it was and throws IoError
/// naming `shown` and `what` ("the figure").
void write_through_temporary(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write,
                             const std::string& what, const std::filesystem::path& shown = {}, Sync sync = Sync::to_disk);

/// Removes the scratch, staging and set-aside folders (".NAME.run-PID", ".NAME.partial-PID",
/// ".NAME.old-PID") that commands writing NAME left in `parent` when they were killed: those whose
/// process no longer exists. A live process's folders are kept.
void remove_stale_scratch(const std::filesystem::path& parent, const std::string& name);

/// Throws IoError unless `target` may be replaced whole: it does not exist, is an empty folder,
/// or is a folder flexgrip wrote — its manifest.json names flexgrip and lists every file in it.
/// Anything else (a folder holding the study, a folder a user filled) is refused with one line
/// that names the folder and the first file flexgrip did not write. `option` names the flag.
void check_replaceable(const std::filesystem::path& target, const std::string& option = "--out");

/// Puts the folder `staged` in place of `target` (which check_replaceable accepted): the old
/// folder set aside, the new one renamed in, the old one removed; on failure the old one is put
/// back. Both must be on one file system (staging folders are made next to their target).
void replace_folder(const std::filesystem::path& staged, const std::filesystem::path& target);

/// A command's --out folder: files are staged next to it and moved in by commit().
class OutputDir {
 public:
  /// What commit() does with a folder that already exists.
  enum class Mode {
    merge,    ///< the staged files replace theirs, every other file is kept
    replace,  ///< the folder is replaced whole, only if flexgrip wrote it (check_replaceable,
              ///< before any work); the caller writes a manifest.json that lists its files
  };
  /// @param target  the folder the user asked for; created on commit
  explicit OutputDir(std::filesystem::path target, Mode mode = Mode::merge);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Writes `name` (relative path) into the staging folder; throws IoError.
  void write(const std::string& name, const std::string& content);
  /// Writes `name` with a writer that takes a path (a plot, a PNG) through
  /// write_through_temporary; its errors name the file in the target folder, never the staging one.
  void write_with(const std::string& name, const std::function<void(const std::filesystem::path&)>& write, const std::string& what);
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
  Mode mode_;
  bool committed_ = false;
};

}  // namespace flexgrip::app
