// `midaas`: the command line of the MIDAAS runtime (model, identify, synth, sim, bench, report).
#include <CLI/CLI.hpp>

#include <string>

#include "platform/core/blas_threads.hpp"
#include "tools/midaas/command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"MIDAAS: adaptive suppression of aeroservoelastic response"};
  app.require_subcommand(1);
  // Before any subcommand runs: the adaptation work shares the cores (platform/core).
  midaas::platform::set_blas_threads(midaas::platform::default_blas_threads());
  app.add_option("--blas-threads", "BLAS threads (default: MIDAAS_BLAS_THREADS, else 1)")
      ->check(CLI::Range(1, 1024))
      ->each([](const std::string& n) { midaas::platform::set_blas_threads(std::stoi(n)); });
  midaas::cli::add_registered_commands(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
