#include "app/output_dir.hpp"

#include "app/errors.hpp"

#include <signal.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace flexgrip::app {

namespace fs = std::filesystem;

void write_whole_file(const fs::path& path, const std::string& content, const fs::path& shown) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw IoError(shown.string() + ": cannot write the file (" + (errno ? std::strerror(errno) : "the disk may be full") + ")");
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

OutputDir::OutputDir(fs::path target) : target_(std::move(target)) {
  if (target_.empty()) throw IoError("--out: an empty path is not a folder");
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
  write_whole_file(p, content, target_ / name);
  files_.push_back(name);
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
  if (!fs::exists(target_)) {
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
