// `midaas report RUN.jsonl`: the adaptation thread's run log (midaas-fcs or midaas fly
// --adapt-log) as tables: every cycle and rollback, and the stage times of each cycle
// (tools/adaptation_report.py, the same tables the adaptation scenarios print).
#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "tools/midaas/command.hpp"

namespace {

void run(const std::string& log) {
  if (!std::filesystem::exists(log)) {
    std::fprintf(stderr, "midaas report: %s: no such run log\n", log.c_str());
    throw midaas::cli::CommandFailed(2);
  }
  const std::string cmd = "/usr/bin/python3 '" +
                          midaas::cli::tools_script("adaptation_report.py").string() + "' '" + log +
                          "'";
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    throw midaas::cli::CommandFailed(WIFEXITED(status) ? WEXITSTATUS(status) : 1);
  }
}

void setup(CLI::App& root) {
  auto log = std::make_shared<std::string>();
  CLI::App* cmd = root.add_subcommand("report", "The adaptation run log as tables");
  cmd->add_option("run", *log, "run log (JSON lines, --adapt-log)")->required();
  cmd->callback([log] { run(*log); });
}

const midaas::cli::Registration reg{&setup};

}  // namespace
