#include "app/output_dir.hpp"

#include "app/errors.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <system_error>

namespace flexgrip::app {

namespace fs = std::filesystem;

namespace {

/// A name beside `path` that no other writer uses: this process, a counter, and the file's own
/// name last, so that a writer choosing its format by the extension (PLplot) still sees it.
fs::path temporary_beside(const fs::path& path) {
  static std::atomic<unsigned> count{0};
  return path.parent_path() / fmt::format(".tmp-{}-{}-{}", ::getpid(), count++, path.filename().string());
}

std::string reason(int error) { return error != 0 ? std::strerror(error) : "the disk may be full"; }

/// fsync of the file at `p`: 0, or the errno that says why not.
int sync_file(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int error = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return error;
}

/// `tmp` renamed over `path`; on failure `tmp` is removed and the errno returned.
int rename_over(const fs::path& tmp, const fs::path& path) {
  if (::rename(tmp.c_str(), path.c_str()) == 0) return 0;
  const int error = errno;
  ::unlink(tmp.c_str());
  return error;
}

/// "D/" and "D/." name the folder D.
fs::path folder_name(fs::path p) {
  while (p.has_parent_path() && (p.filename().empty() || p.filename() == ".") && p.parent_path() != p) p = p.parent_path();
  return p;
}

}  // namespace

void write_whole_file(const fs::path& path, const std::string& content, const fs::path& shown, Sync sync) {
  const fs::path& name = shown.empty() ? path : shown;
  const fs::path tmp = temporary_beside(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(name.string() + ": cannot write the file (" + reason(errno) + ")");
  int error = 0;
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (error == 0 && sync == Sync::to_disk && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw IoError(name.string() + ": cannot write the file (" + reason(error) + "); nothing was changed");
  }
  if (const int e = rename_over(tmp, path); e != 0) throw IoError(name.string() + ": cannot write the file (" + reason(e) + ")");
}

void write_through_temporary(const fs::path& path, const std::function<void(const fs::path&)>& write, const std::string& what,
                             const fs::path& shown, Sync sync) {
  const fs::path& name = shown.empty() ? path : shown;
  if (!path.parent_path().empty() && !fs::is_directory(path.parent_path())) throw IoError(name.string() + ": the folder does not exist");
  const fs::path tmp = temporary_beside(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (const std::exception& e) {
    fs::remove(tmp, ec);
    std::string why = e.what();  // the writer's message names the temporary: said once, as the file
    if (const auto at = why.find(tmp.string()); at != std::string::npos)
      why.erase(at, tmp.string().size() + (why.compare(at + tmp.string().size(), 2, ": ") == 0 ? 2 : 0));
    throw IoError(name.string() + ": cannot write " + what + " (" + one_line(why) + "); nothing was changed");
  }
  // a writer that reports nothing may still have lost its bytes: an empty file is no figure
  if (!fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0 || ec) {
    fs::remove(tmp, ec);
    throw IoError(name.string() + ": cannot write " + what + " (the file came out empty; the disk may be full); nothing was changed");
  }
  if (const int e = sync == Sync::to_disk ? sync_file(tmp) : 0; e != 0) {
    fs::remove(tmp, ec);
    throw IoError(name.string() + ": cannot write " + what + " (" + reason(e) + "); nothing was changed");
  }
  if (const int e = rename_over(tmp, path); e != 0) throw IoError(name.string() + ": cannot write " + what + " (" + reason(e) + ")");
}

void remove_stale_scratch(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    for (const std::string kind : {".run-", ".old-", ".partial-"}) {
      const std::string prefix = "." + name + kind;
      if (f.rfind(prefix, 0) != 0) continue;
      const std::string pid = f.substr(prefix.size());
      if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      const long n = std::stol(pid);
      if (n == ::getpid() || (::kill(static_cast<pid_t>(n), 0) == 0 || errno == EPERM)) continue;  // alive
      std::error_code rec;
      fs::remove_all(e.path(), rec);
    }
  }
}

void check_replaceable(const fs::path& target_in, const std::string& option) {
  const fs::path target = folder_name(target_in);
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  if (!fs::is_directory(target, ec)) throw IoError(target.string() + ": exists and is not a folder");
  std::vector<std::string> present;
  for (auto it = fs::recursive_directory_iterator(target, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (!it->is_directory()) present.push_back(fs::relative(it->path(), target).generic_string());
  if (ec) throw IoError(option + " " + target.string() + ": cannot be read (" + ec.message() + ")");
  if (present.empty()) return;
  std::set<std::string> owned;
  bool ours = false;
  const fs::path manifest = target / "manifest.json";
  if (fs::is_regular_file(manifest, ec) && fs::file_size(manifest, ec) < (std::uintmax_t{64} << 20)) {
    std::ifstream in(manifest);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    ours = j.is_object() && j.contains("flexgrip_version");
    const auto take = [&owned](const nlohmann::json& list) {
      if (list.is_array())
        for (const auto& f : list)
          if (f.is_string()) owned.insert(f.get<std::string>());
    };
    if (ours) {
      take(j.value("files", nlohmann::json()));
      if (const auto s = j.find("stages"); s != j.end() && s->is_array())  // a run's manifest before "files"
        for (const auto& stage : *s)
          if (stage.is_object()) take(stage.value("files", nlohmann::json()));
      owned.insert({"manifest.json", "report.md", "report.html"});
    }
  }
  if (!ours)
    throw IoError(
        fmt::format("{} {}: the folder is not empty and holds no flexgrip manifest.json; flexgrip replaces only a folder it "
                    "wrote: name a new or empty folder",
                    option, target.string()));
  for (const auto& f : present)
    if (!owned.count(f))
      throw IoError(
          fmt::format("{} {}: holds {}, which flexgrip did not write; flexgrip replaces only a folder it wrote: move the file "
                      "or name a new or empty folder",
                      option, target.string(), f));
}

void replace_folder(const fs::path& staged, const fs::path& target_in) {
  const fs::path target = folder_name(target_in);
  const fs::path old = fs::absolute(target).parent_path() / ("." + target.filename().string() + ".old-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(old, ec);
  const bool existed = fs::exists(target, ec);
  if (existed) {
    if (!fs::is_directory(target, ec)) throw IoError(target.string() + ": exists and is not a folder");
    fs::rename(target, old, ec);
    if (ec) throw IoError(target.string() + ": cannot replace the folder (" + ec.message() + ")");
  }
  fs::rename(staged, target, ec);
  if (ec) {
    std::error_code back;
    if (existed) fs::rename(old, target, back);
    throw IoError(target.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
  fs::remove_all(old, ec);
}

OutputDir::OutputDir(fs::path target, Mode mode) : target_(folder_name(std::move(target))), mode_(mode) {
  if (target_.empty()) throw IoError("--out: an empty path is not a folder");
  if (mode_ == Mode::replace) check_replaceable(target_);
  const fs::path parent = fs::absolute(target_).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  remove_stale_scratch(parent, target_.filename().string());
  staging_ = parent / ("." + target_.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec)
    throw IoError(target_.string() + ": cannot create an output folder next to it (" + ec.message() + ")");
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void OutputDir::write(const std::string& name, const std::string& content) {
  const fs::path p = staging_ / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  write_whole_file(p, content, target_ / name, Sync::staged);
  files_.push_back(name);
}

void OutputDir::write_with(const std::string& name, const std::function<void(const fs::path&)>& write, const std::string& what) {
  write_through_temporary(stage(name), write, what, target_ / name, Sync::staged);
}

std::filesystem::path OutputDir::stage(const std::string& name) {
  const fs::path p = staging_ / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  files_.push_back(name);
  return p;
}

void OutputDir::commit() {
  std::error_code ec;
  if (mode_ == Mode::replace) {
    if (std::find(files_.begin(), files_.end(), "manifest.json") == files_.end())
      throw std::logic_error("OutputDir: a folder replaced whole needs the manifest.json that lists its files");
    replace_folder(staging_, target_);
  } else if (!fs::exists(target_)) {
    fs::rename(staging_, target_, ec);
    if (ec) throw IoError(target_.string() + ": cannot create the output folder (" + ec.message() + ")");
  } else {
    if (!fs::is_directory(target_)) throw IoError(target_.string() + ": exists and is not a folder");
    for (const auto& name : files_) {
      const fs::path dst = target_ / name;
      fs::create_directories(dst.parent_path(), ec);
      fs::rename(staging_ / name, dst, ec);
      if (ec) throw IoError(dst.string() + ": cannot write the file (" + ec.message() + ")");
    }
    fs::remove_all(staging_, ec);
  }
  committed_ = true;
}

}  // namespace flexgrip::app
