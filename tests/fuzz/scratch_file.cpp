#include "tests/fuzz/scratch_file.hpp"

#include <unistd.h>

#include <fstream>

namespace midaas::test {
namespace {

// In memory where the host has /dev/shm: ext4 flushes a file rewritten in place to disk
// (auto_da_alloc), some milliseconds for every input.
std::filesystem::path scratch_parent() {
  std::error_code ec;
  return std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                       : std::filesystem::temp_directory_path();
}

// Created on first use, removed with everything in it when the process exits normally.
class ScratchFolder {
 public:
  ScratchFolder() : path_(scratch_parent() / ("midaas-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const std::filesystem::path& folder() {
  static const ScratchFolder scratch;
  return scratch.path();
}

}  // namespace

std::filesystem::path scratch_path(const std::string& name) {
  return folder() / name;
}

std::filesystem::path scratch_file(const std::string& name, const std::uint8_t* data,
                                   std::size_t size) {
  const std::filesystem::path file = scratch_path(name);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

void remove_scratch_file(const std::string& name) {
  std::error_code ignored;
  std::filesystem::remove(scratch_path(name), ignored);
}

}  // namespace midaas::test
