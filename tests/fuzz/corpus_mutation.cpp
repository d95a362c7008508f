#include "tests/fuzz/corpus_mutation.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <random>
#include <string_view>
#include <vector>

namespace midaas::test {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Text that breaks parsers of numbers, JSON and CSV: overflow to infinity, NaN spellings,
// integers beyond 64 bits, small counts and indices, empty containers, stray separators.
// clang-format off
constexpr std::array<std::string_view, 25> kTokens = {
    "1e999", "-1e999", "nan", "inf", "-0", "0", "-1", "2", "3", "1e308", "1e-320",
    "4294967296", "18446744073709551616", "-9223372036854775809",
    "\"\"", "[]", "{}", "null", "true", "[[", "]]", ",", "\n", "\"x\":", "100"};
// clang-format on

// Little-endian 32-bit values that make binary headers lie (.mat tag types and sizes).
constexpr std::array<std::uint32_t, 8> kWords = {0u,          1u,          2u,          8u,
                                                 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu, 0x10000u};

Bytes read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, const std::vector<Bytes>& corpus) : rng_(seed), corpus_(corpus) {}

  Bytes next() {
    Bytes b = corpus_[pick(corpus_.size())];
    // Most byte edits of JSON are syntax errors, which stop a loader at its first check: half of
    // a JSON seed's edits replace a number instead and keep the text parseable.
    const bool json = !b.empty() && (b.front() == '{' || b.front() == '[');
    const std::size_t edits = 1 + pick(4);
    for (std::size_t k = 0; k < edits; ++k)
      edit(b, json && pick(2) == 0 ? kNumberToToken : pick(kEditKinds));
    return b;
  }

 private:
  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

  static constexpr std::size_t kEditKinds = 8, kNumberToToken = 3;

  void edit(Bytes& b, std::size_t kind) {
    const std::size_t at = pick(b.size() + 1);
    switch (kind) {
      case 0:
        if (!b.empty())
          b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << pick(8));
        break;
      case 1:
        if (!b.empty())
          b[pick(b.size())] = static_cast<std::uint8_t>(pick(256));
        break;
      case 2: {
        const std::string_view t = kTokens[pick(kTokens.size())];
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), t.begin(), t.end());
        break;
      }
      case kNumberToToken: {  // a number's digits replaced by a token
        const auto digit = std::find_if(b.begin() + static_cast<std::ptrdiff_t>(at), b.end(),
                                        [](std::uint8_t c) { return c >= '0' && c <= '9'; });
        const auto end = std::find_if(digit, b.end(), [](std::uint8_t c) {
          return !(c >= '0' && c <= '9') && c != '.' && c != 'e' && c != '-';
        });
        const std::string_view t = kTokens[pick(kTokens.size())];
        const auto pos = b.erase(digit, end);
        b.insert(pos, t.begin(), t.end());
        break;
      }
      case 4: {
        if (b.size() < 4)
          break;
        const std::uint32_t w = kWords[pick(kWords.size())];
        const std::size_t p = pick(b.size() - 3) & ~std::size_t{3};  // .mat fields are aligned
        for (std::size_t i = 0; i < 4; ++i)
          b[p + i] = static_cast<std::uint8_t>(w >> (8 * i));
        break;
      }
      case 5:  // cut a range
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at),
                b.begin() + static_cast<std::ptrdiff_t>(at + pick(b.size() - at + 1)));
        break;
      case 6: {  // repeat a range
        if (b.empty())
          break;
        const std::size_t from = pick(b.size());
        const Bytes piece(
            b.begin() + static_cast<std::ptrdiff_t>(from),
            b.begin() + static_cast<std::ptrdiff_t>(
                            from + 1 + pick(std::min<std::size_t>(b.size() - from, 64))));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), piece.begin(),
                 piece.end());
        break;
      }
      default: {  // splice: this input's head, another's tail
        const Bytes& other = corpus_[pick(corpus_.size())];
        const std::size_t from = pick(other.size() + 1);
        b.resize(at);
        b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
    }
  }

  std::mt19937_64 rng_;
  const std::vector<Bytes>& corpus_;
};

std::string failure(const std::string& broken, const Bytes& input, const std::string& what,
                    const std::filesystem::path& corpus) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "midaas-fuzz-failures";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / corpus.filename();
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(input.data()),
             static_cast<std::streamsize>(input.size()));
  return what + ": " + broken + " (input saved as " + file.string() + ")";
}

}  // namespace

std::filesystem::path corpus_dir(const std::string& name) {
  return std::filesystem::path(MIDAAS_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / name;
}

std::string replay_and_mutate(FuzzTarget target, const std::filesystem::path& corpus,
                              std::uint64_t seed, int mutations) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(corpus))
    files.push_back(entry.path());
  std::sort(files.begin(), files.end());  // directory order is not deterministic
  if (files.empty())
    return corpus.string() + ": empty corpus";
  std::vector<Bytes> seeds;
  for (const auto& f : files) {
    seeds.push_back(read_bytes(f));
    const Bytes& b = seeds.back();
    if (std::string broken = target(b.data(), b.size()); !broken.empty())
      return failure(broken, b, "corpus file " + f.filename().string(), corpus);
  }
  Mutator mutator(seed, seeds);
  for (int k = 0; k < mutations; ++k) {
    const Bytes b = mutator.next();
    if (std::string broken = target(b.data(), b.size()); !broken.empty())
      return failure(broken, b, "mutation " + std::to_string(k), corpus);
  }
  return "";
}

}  // namespace midaas::test
