#pragma once
// Each `midaas` subcommand lives in its own cmd_*.cpp and registers itself here at static
// initialisation, so adding a command touches no other file:
//
//   namespace { void setup(CLI::App& app) { ... } const midaas::cli::Registration reg{&setup}; }
//
// A command that fails prints its message to stderr and throws CommandFailed with the exit code.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

namespace midaas::cli {

using CommandSetup = void (*)(CLI::App& root);

struct Registration {
  explicit Registration(CommandSetup setup);
};

// Adds every registered command to root.
void add_registered_commands(CLI::App& root);

// The subcommand `name` of parent, created on first use: lets `model poles` and `model export`
// (or `bench timer` and `bench loop`) live in different files.
CLI::App& command_group(CLI::App& parent, const std::string& name, const std::string& description);

// tools/NAME of the source tree the executable was built in (the build tree sits beside it),
// else the relative path tools/NAME.
std::filesystem::path tools_script(const std::string& name);

// Thrown by a command callback after printing why it failed.
struct CommandFailed : CLI::RuntimeError {
  explicit CommandFailed(int exit_code = 1) : CLI::RuntimeError(exit_code) {}
};

}  // namespace midaas::cli
