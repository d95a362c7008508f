#include "tools/midaas/command.hpp"

#include <vector>

namespace midaas::cli {
namespace {

std::vector<CommandSetup>& registry() {
  static std::vector<CommandSetup> setups;
  return setups;
}

}  // namespace

Registration::Registration(CommandSetup setup) {
  registry().push_back(setup);
}

void add_registered_commands(CLI::App& root) {
  for (CommandSetup setup : registry())
    setup(root);
}

CLI::App& command_group(CLI::App& parent, const std::string& name, const std::string& description) {
  for (CLI::App* existing : parent.get_subcommands({})) {
    if (existing->get_name() == name)
      return *existing;
  }
  CLI::App* group = parent.add_subcommand(name, description);
  group->require_subcommand(1);
  return *group;
}

std::filesystem::path tools_script(const std::string& name) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto candidate = exe.parent_path().parent_path().parent_path() / "tools" / name;
    if (std::filesystem::exists(candidate))
      return candidate;
  }
  return "tools/" + name;
}

}  // namespace midaas::cli
