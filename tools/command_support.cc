// What several subcommands share: the scenario arguments, the run's report, progress lines.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "plugins/base/atomic_file.h"
#include "plugins/base/exit_status.h"
#include "plugins/base/text.h"
#include "tools/commands.h"

namespace gymsim::tools {

void ScenarioArgs::add_to(CLI::App* c, const CommandDoc& doc) {
  c->add_option("scenario", path, doc["scenario"])->required();
  c->add_option("--duration", duration, doc["duration"]);
  c->add_option("--set", sets, doc["set"] + ", as name=value (repeatable)");
}

Scenario ScenarioArgs::load() const {
  std::vector<std::string> overrides = sets;
  if (duration) overrides.push_back(fmt::format("run.duration={}", *duration));
  return load_scenario(path, overrides);
}

std::map<std::string, std::string> ScenarioArgs::flags() { return {{"overrides", "--set"}}; }

int report_run(const nlohmann::json& summary, const RunResult& r, const char* command) {
  std::cout << summary.dump(2) << std::endl;
  for (const std::string& note : r.notes) std::fprintf(stderr, "gymsim: note: %s\n", note.c_str());
  if (r.saturated_steps > 0) {
    std::fprintf(stderr,
                 "gymsim: note: an actuator limit bound on %ld of %ld steps (largest commanded "
                 "|u| %.4g N m, applied %.4g N m)\n",
                 r.saturated_steps, r.steps, r.max_abs_u_commanded, r.max_abs_u);
  }
  if (r.status == RunStatus::ok) return kExitOk;
  std::fprintf(stderr, "gymsim: %s%s: %s\n", command, to_string(r.status), r.message.c_str());
  return kExitRunNotOk;
}

std::vector<double> numbers_of(const char* flag, const std::string& text) {
  try {
    return parse_numbers(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(flag) + ": " + e.what());
  }
}

void probe_output(const std::string& path) {
  if (!path.empty()) AtomicFile file(path);
}

void check_distinct_files(const std::vector<NamedFile>& files) {
  namespace fs = std::filesystem;
  const auto same = [](const std::string& a, const std::string& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
    const fs::path ca = fs::weakly_canonical(fs::absolute(a), ec);
    const fs::path cb = fs::weakly_canonical(fs::absolute(b), ec);
    return !ec && ca == cb;
  };
  for (size_t i = 0; i < files.size(); ++i) {
    for (size_t j = i + 1; j < files.size(); ++j) {
      const NamedFile &a = files[i], &b = files[j];
      if (a.path.empty() || b.path.empty() || !(a.output || b.output) || !same(a.path, b.path))
        continue;
      const NamedFile& in = a.output ? b : a;
      throw std::invalid_argument(
          a.output && b.output
              ? fmt::format("{} and {} name the same file {}: give each output its own name",
                            a.flag, b.flag, b.path)
              : fmt::format("{} names {}, which is {} this command reads: the output would "
                            "overwrite it",
                            (a.output ? a : b).flag, (a.output ? a : b).path, in.flag));
    }
  }
}

void progress_line(const std::string& text) {
  if (isatty(fileno(stderr))) {
    std::fprintf(stderr, "\r%s\033[K", text.c_str());
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
}

void progress_header(const std::string& text) {
  if (isatty(fileno(stderr))) std::fprintf(stderr, "%s\n", text.c_str());
}

void progress_done() {
  if (isatty(fileno(stderr))) std::fprintf(stderr, "\n");
}

void progress_clear() {
  if (isatty(fileno(stderr))) std::fprintf(stderr, "\r\033[K");
}

Progress progress_for(const char* what) {
  return [what](double t, double duration, long sections) {
    progress_line(progress_text(what, t, duration, sections));
  };
}

Notify notes_to_stderr() {
  return [](const std::string& line) {
    if (isatty(fileno(stderr))) progress_line(line);
  };
}

std::string shipped_path(const std::string& relative) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path() / ".." / "share" / "gymsim" / relative;
    if (std::filesystem::exists(installed, ec)) return installed.lexically_normal().string();
  }
  return (std::filesystem::path(GYMSIM_SOURCE_DIR) / relative).string();
}

}  // namespace gymsim::tools
