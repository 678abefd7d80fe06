#include "driver/plots.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "core/data_dir.hpp"
#include "core/errors.hpp"

extern char** environ;

namespace mlsale {

namespace {

// Runs argv with PYTHONPATH=<tools> prepended to the environment; returns its exit status.
int run_tool(const std::vector<std::string>& argv, const std::string& tools) {
  std::vector<std::string> env{"PYTHONPATH=" + tools, "MPLBACKEND=Agg"};
  for (char** e = environ; *e; ++e) {
    const std::string v = *e;
    if (v.rfind("PYTHONPATH=", 0) == 0)
      env[0] += ":" + v.substr(11);
    else if (v.rfind("MPLBACKEND=", 0) != 0)
      env.push_back(v);
  }
  std::vector<char*> args, envp;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  args.push_back(nullptr);
  envp.push_back(nullptr);
  // The tool writes to the same stdout and stderr: what the run has printed goes first.
  std::cout.flush();
  std::cerr.flush();
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), envp.data()) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace

std::string plot_python() {
  if (const char* p = std::getenv("MLSALE_PYTHON"); p && *p) return p;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

std::vector<std::string> plot_run(const DriverContext& ctx, const std::string& field) {
  const std::string h5 = ctx.output_path("h5");
  if (!std::filesystem::exists(h5)) throw IoError("--plot: " + h5 + " was not written");
  const std::string tools = data_dir() + "/tools";
  const std::string python = plot_python();
  const std::string stem = (std::filesystem::path(ctx.out_dir) / ctx.name).string();
  const std::vector<std::vector<std::string>> commands{
      {python, "-m", "mlsale_tools", "plot-field", h5, "--field", field, "-o", stem + "_field.png"},
      {python, "-m", "mlsale_tools", "plot-series", h5, "--allow-empty", "-o",
       stem + "_series.png"}};
  std::vector<std::string> written;
  for (const auto& c : commands) {
    std::filesystem::remove(c.back());  // no picture of an earlier run left behind
    if (const int rc = run_tool(c, tools); rc != 0) {
      std::string line;
      for (const auto& w : c) line += (line.empty() ? "" : " ") + w;
      throw IoError("--plot: '" + line + "' exited with " + std::to_string(rc) +
                    " (PYTHONPATH=" + tools + "; set MLSALE_PYTHON to choose the interpreter)");
    }
    if (std::filesystem::exists(c.back())) written.push_back(c.back());
  }
  return written;
}

}  // namespace mlsale
