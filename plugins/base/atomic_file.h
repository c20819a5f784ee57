// Outputs published whole. Every writer builds its output under a temporary name of its own in
// the target's folder, NAME.<host>.<pid>.<8 hex digits>.partial, and publishes it with one rename:
// a file by rename(2), a directory by an atomic exchange with the old one (renameat2's
// RENAME_EXCHANGE), the old one removed afterwards. So two writers, a full disk or a kill at any
// moment leave NAME holding one complete result, the old or a new one. A writer that dies leaves
// its temporary behind; the next writer of NAME on the same host removes it once its process is
// gone. tools/figure_support.py follows the same scheme for figure sets.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

namespace gymsim {

// A fresh temporary name for one writer of PATH, in PATH's folder.
std::string temporary_name(const std::string& path);

// Removes the temporaries of PATH left by writers on this host whose process has ended.
void remove_stale_temporaries(const std::string& path);

// Whether ENTRY (a file name) is a temporary of NAME written by any writer on any host:
// NAME.<host>.<pid>.<8 hex digits>.partial.
bool is_temporary_of(const std::string& entry, const std::string& name);

// Whether ENTRY (a file name) is a temporary of any name written by this process on this host.
bool is_own_temporary(const std::string& entry);

// A file written under temporary_name(PATH) and renamed to PATH by commit(). Destroyed
// uncommitted, it removes the temporary, so a failed job never leaves a file that looks finished.
class AtomicFile {
 public:
  // Opens the temporary for writing; throws std::runtime_error "cannot write SHOWN: reason" (also
  // when PATH is a directory, before anything is written). SHOWN is PATH unless given: the name
  // the file will have for the user (a run directory's staging path is not).
  explicit AtomicFile(std::string path, std::string shown = {});
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() const { return f_; }
  void write(const std::string& text);
  // Flushes, closes and renames into place; throws on any I/O error, leaving no temporary.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, shown_, partial_;
  std::FILE* f_ = nullptr;
};

// A directory built under temporary_name(DIR) and published as DIR by commit(), replacing the old
// DIR as a whole. An existing DIR is replaced only if every entry in it, down to the files in its
// folders, is one the writer wrote (`foreign` says), so a user's file is never deleted; destroyed
// uncommitted, the temporary goes.
class AtomicDirectory {
 public:
  // The part of an entry of DIR (its path) that the writer did not write, as a path relative to
  // DIR ("figures/notes.txt"), or "" when all of it is the writer's.
  using Foreign = std::function<std::string(const std::filesystem::path& entry)>;

  // Throws std::runtime_error "cannot write DIR: reason" when DIR is not a directory, is the root
  // of the file system, or holds an entry the writer did not write (the reason names it), or
  // when the temporary cannot be made.
  AtomicDirectory(const std::string& dir, const Foreign& foreign);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  // where the files go until commit()
  const std::string& staging() const { return staging_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  std::string path_, staging_;
  bool committed_ = false;
};

// Checks that PATH can be published as a file (it is not a directory) and that its folder exists;
// throws std::runtime_error "cannot write PATH: reason". For writers that open files themselves.
void check_output_file(const std::string& path);

// Renames the finished temporary PARTIAL to PATH, removing PARTIAL if that fails; throws
// std::runtime_error "cannot write PATH: reason".
void publish_file(const std::string& partial, const std::string& path);

}  // namespace gymsim
