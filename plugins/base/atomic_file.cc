#include "plugins/base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <vector>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace fs = std::filesystem;
namespace {

// why: the errno's text when code is one, else the text given
[[noreturn]] void cannot_write(const std::string& path, const std::string& why, int code = 0) {
  throw FileError("cannot write " + path + ": " + why, code);
}

[[noreturn]] void cannot_write(const std::string& path, int code) {
  cannot_write(path, std::strerror(code), code);
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0 || !*name) return "localhost";
  return name;
}

// PATH without trailing separators; "." and ".." made absolute, so that a sibling exists. The
// root stays the root ("/", "//", "/." and "../.." from near it all end there).
fs::path normalized(const std::string& path) {
  fs::path p(path);
  const auto strip = [&p] {
    while (p.has_relative_path() && p.filename().empty()) p = p.parent_path();
  };
  strip();
  if (p.filename() == "." || p.filename() == "..") p = fs::absolute(p).lexically_normal();
  strip();
  return p;
}

// ENTRY as a temporary of NAME: the writer's host and pid, if it is one
struct Temporary {
  std::string host;
  pid_t pid = 0;
};
std::optional<Temporary> parse_temporary(const std::string& entry, const std::string& name) {
  const std::string suffix = ".partial";
  if (entry.size() <= name.size() + 1 + suffix.size() || entry.compare(0, name.size(), name) ||
      entry[name.size()] != '.' ||
      entry.compare(entry.size() - suffix.size(), suffix.size(), suffix))
    return std::nullopt;
  // <host>.<pid>.<hex8>: the last two fields fixed, the host any non-empty name
  const std::string middle =
      entry.substr(name.size() + 1, entry.size() - name.size() - 1 - suffix.size());
  const size_t hex = middle.rfind('.');
  if (hex == std::string::npos || hex == 0 || middle.size() - hex - 1 != 8 ||
      middle.find_first_not_of("0123456789abcdef", hex + 1) != std::string::npos)
    return std::nullopt;
  const size_t dot = middle.rfind('.', hex - 1);
  if (dot == std::string::npos || dot == 0) return std::nullopt;
  const std::string pid = middle.substr(dot + 1, hex - dot - 1);
  if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return Temporary{middle.substr(0, dot), static_cast<pid_t>(std::stol(pid))};
}

// the pid of a temporary of NAME written on this host, or 0 if ENTRY is not one
pid_t temporary_owner(const std::string& entry, const std::string& name, const std::string& host) {
  const std::optional<Temporary> t = parse_temporary(entry, name);
  return t && t->host == host ? t->pid : 0;
}

}  // namespace

bool is_temporary_of(const std::string& entry, const std::string& name) {
  return parse_temporary(entry, name).has_value();
}

bool is_own_temporary(const std::string& entry) {
  const std::string own = "." + host_name() + "." + std::to_string(getpid()) + ".";
  const size_t at = entry.rfind(own);
  return at != std::string::npos && at > 0 && is_temporary_of(entry, entry.substr(0, at));
}

std::string temporary_name(const std::string& path) {
  std::random_device random;
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(random()));
  return normalized(path).string() + "." + host_name() + "." + std::to_string(getpid()) + "." +
         hex + ".partial";
}

void remove_stale_temporaries(const std::string& path) {
  const fs::path p = normalized(path);
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string name = p.filename().string(), host = host_name();
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t owner = temporary_owner(it->path().filename().string(), name, host);
    if (owner > 0 && kill(owner, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

void check_output_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  if (fs::is_directory(s)) cannot_write(path, "it is a directory");
  if (fs::exists(s) && !fs::is_regular_file(s)) cannot_write(path, "it is not a regular file");
  const fs::path folder = normalized(path).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    cannot_write(path, "no such folder " + folder.string(), ENOENT);
}

void publish_file(const std::string& partial, const std::string& path) {
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const int code = errno;
    std::error_code ec;
    fs::remove(partial, ec);
    cannot_write(path, code);
  }
}

AtomicFile::AtomicFile(std::string path, std::string shown)
    : path_(std::move(path)), shown_(shown.empty() ? path_ : std::move(shown)) {
  check_output_file(path_);
  remove_stale_temporaries(path_);
  partial_ = temporary_name(path_);
  f_ = std::fopen(partial_.c_str(), "wbx");
  if (!f_) cannot_write(shown_, errno);
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    std::error_code ec;
    fs::remove(partial_, ec);
  }
}

void AtomicFile::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) cannot_write(shown_, errno);
}

void AtomicFile::commit() {
  // on disk before the rename, so a crash never publishes an empty file
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_) && fsync(fileno(f_)) == 0;
  const int error = errno;
  const int close_status = std::fclose(f_);
  f_ = nullptr;
  if (!ok || close_status != 0) {
    std::error_code ec;
    fs::remove(partial_, ec);
    cannot_write(shown_, ok ? errno : error);
  }
  publish_file(partial_, path_);
}

AtomicDirectory::AtomicDirectory(const std::string& dir, const Foreign& foreign)
    : path_(normalized(dir).string()) {
  if (fs::path(path_) == fs::path(path_).root_path())
    cannot_write(dir, "it is the root of the file system; name a folder for the outputs");
  std::error_code ec;
  const fs::file_status s = fs::status(path_, ec);
  if (fs::exists(s) && !fs::is_directory(s)) cannot_write(dir, "it is not a directory");
  if (fs::exists(s)) {
    std::vector<fs::path> entries;
    for (fs::directory_iterator it(path_, ec), end; !ec && it != end; it.increment(ec))
      entries.push_back(it->path());
    if (ec) cannot_write(dir, ec.message());
    std::sort(entries.begin(), entries.end());  // the same entry named on every run
    for (const fs::path& entry : entries) {
      const std::string other = foreign(entry);
      if (!other.empty())
        cannot_write(dir, "it holds " + other +
                              ", which gymsim did not write there (move it, or choose another "
                              "folder)");
    }
  }
  const fs::path parent = fs::path(path_).parent_path();
  if (!parent.empty() && (fs::create_directories(parent, ec), ec)) cannot_write(dir, ec.message());
  remove_stale_temporaries(path_);
  staging_ = temporary_name(path_);
  if (!fs::create_directory(staging_, ec)) cannot_write(dir, ec ? ec.message() : "name taken");
}

AtomicDirectory::~AtomicDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void AtomicDirectory::commit() {
  // Swapped with the old directory in one step where the file system can (ext4, xfs, btrfs,
  // tmpfs); else the old one is moved aside first. Another writer publishing at the same moment
  // makes a step fail with EEXIST or ENOTEMPTY: try again.
  for (int attempt = 0; attempt < 16; ++attempt) {
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) == 0) {
      committed_ = true;
      std::error_code ec;
      fs::remove_all(staging_, ec);  // now the old directory
      return;
    }
    if (errno == ENOENT || errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
      const std::string old = temporary_name(path_);
      const bool moved = std::rename(path_.c_str(), old.c_str()) == 0;
      if (std::rename(staging_.c_str(), path_.c_str()) == 0) {
        committed_ = true;
        std::error_code ec;
        if (moved) fs::remove_all(old, ec);
        return;
      }
      const int error = errno;
      if (moved) std::rename(old.c_str(), path_.c_str());
      if (error != EEXIST && error != ENOTEMPTY) cannot_write(path_, error);
    } else if (errno != EEXIST && errno != ENOTEMPTY) {
      cannot_write(path_, errno);
    }
  }
  cannot_write(path_, "other writers kept replacing it");
}

}  // namespace gymsim
