// An output file written under a temporary name (NAME.partial) and renamed
// to NAME by commit(). Destroyed uncommitted, it removes the temporary, so an
// interrupted or failed job never leaves a file that looks finished.
#pragma once

#include <cstdio>
#include <string>

namespace gymsim {

class AtomicFile {
 public:
  // Opens PATH.partial for writing; throws std::runtime_error "cannot write PATH: reason".
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() const { return f_; }
  void write(const std::string& text);
  // Flushes, closes and renames into place; throws on any I/O error.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, partial_;
  std::FILE* f_ = nullptr;
};

}  // namespace gymsim
