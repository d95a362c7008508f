#include "adapt/lti/mat_element_check.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace midaas::lti {
namespace {

constexpr std::uint32_t kMiMatrix = 14, kMiCompressed = 15;
// mxClassID: cell, struct, char, sparse; the dense numeric classes double .. uint64 are 6 .. 15;
// opaque (MCOS objects) 17.
constexpr std::uint32_t kCellClass = 1, kStructClass = 2, kCharClass = 4, kSparseClass = 5,
                        kDoubleClass = 6, kUint64Class = 15, kOpaqueClass = 17;
constexpr std::size_t kSmallestElement = 8;  // a tag alone
// zlib inflates at most 1032:1; a compressed variable is inflated up to that or its end.
constexpr std::size_t kMaxInflation = 1032;

struct Tag {
  std::uint32_t type = 0;
  std::size_t data = 0;  // payload offset
  std::size_t size = 0;  // payload bytes
  std::size_t next = 0;  // offset of the following element
};

std::uint32_t u32(std::string_view b, std::size_t at, bool swap) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return swap ? __builtin_bswap32(v) : v;
}

// The data element starting at `at`, if it lies within [at, end).
std::optional<Tag> tag_at(std::string_view b, std::size_t at, std::size_t end, bool swap) {
  if (at > end || end - at < 8)
    return std::nullopt;
  const std::uint32_t first = u32(b, at, swap);
  Tag t;
  if ((first >> 16) != 0) {  // small element: up to 4 bytes inside the tag
    t = {first & 0xFFFF, at + 4, first >> 16, at + 8};
    return t.size <= 4 ? std::optional<Tag>(t) : std::nullopt;
  }
  t.type = first;
  t.data = at + 8;
  t.size = u32(b, at + 4, swap);
  if (t.size > end - t.data)
    return std::nullopt;
  t.next = t.data + (t.size + 7) / 8 * 8;
  return t;
}

std::optional<std::string> inflate_all(std::string_view compressed) {
  std::string out;
  z_stream z{};
  if (inflateInit(&z) != Z_OK)
    return std::nullopt;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  z.avail_in = static_cast<uInt>(compressed.size());
  const std::size_t limit = kMaxInflation * compressed.size() + 64;
  int rc = Z_OK;
  while (rc == Z_OK && out.size() < limit) {
    const std::size_t done = out.size();
    out.resize(std::min(limit, done + 65536));
    z.next_out = reinterpret_cast<Bytef*>(out.data() + done);
    z.avail_out = static_cast<uInt>(out.size() - done);
    rc = inflate(&z, Z_NO_FLUSH);
    out.resize(out.size() - z.avail_out);
  }
  inflateEnd(&z);
  return out;  // a damaged stream is still checked as far as it inflated
}

// `where` with the array's name when it has a printable one (a cell's elements have none).
std::string with_name(std::string_view b, const Tag& name, const std::string& where) {
  if (name.size == 0 || name.size > 63 || name.data + name.size > b.size())
    return where;
  const std::string_view text = b.substr(name.data, name.size);
  const bool printable =
      std::all_of(text.begin(), text.end(), [](char c) { return c > ' ' && c < 127; });
  return printable ? where + " (\"" + std::string(text) + "\")" : where;
}

// One miMATRIX payload [begin, end): its element count against its bytes; the elements of a cell
// or struct go on `pending` (a work list, not recursion: nesting depth is the file's to choose).
Status check_matrix(std::string_view b, std::size_t begin, std::size_t end, bool swap,
                    std::vector<std::pair<std::size_t, std::size_t>>& pending,
                    const std::string& where) {
  // Every class starts with its array flags (libmatio reads a fixed 16 bytes, whatever their
  // tag says), then two complete data elements (dimensions or name, name or class): libmatio
  // allocates what their tags announce (a name of 2 GB, 2^30 dimensions) before it reads them.
  const auto dims = end - begin >= 16 ? tag_at(b, begin + 16, end, swap) : std::nullopt;
  const auto name = dims ? tag_at(b, dims->next, end, swap) : std::nullopt;
  if (!name)
    return make_error(where, "is corrupt: its array header runs past its " +
                                 std::to_string(end - begin) + " bytes");
  const std::string named = with_name(b, *name, where);
  const std::uint32_t cls = u32(b, begin + 8, swap) & 0xFF;
  const bool container = cls == kCellClass || cls == kStructClass;
  const bool dense = cls == kCharClass || (cls >= kDoubleClass && cls <= kUint64Class);
  if (cls == kSparseClass || cls == kOpaqueClass)
    return {};  // sparse: dimensions beyond its data; opaque: no dimensions (another layout)
  std::size_t at = name->next;
  std::size_t per_element = 1;  // data elements per array element: 1, or the struct's fields
  if (cls == kStructClass) {
    const auto length = tag_at(b, at, end, swap);
    const auto names = length ? tag_at(b, length->next, end, swap) : std::nullopt;
    if (!names || length->size < 4 || u32(b, length->data, swap) == 0)
      return make_error(named, "is corrupt: a struct's field names are missing or of length 0");
    per_element = names->size / u32(b, length->data, swap);
    at = names->next;
  }
  // A container's elements are data elements (8 bytes at least); a dense array's a byte at least
  // (MATLAB may store doubles as uint8).
  const std::size_t room = (end > at ? end - at : 0) / (container ? kSmallestElement : 1);
  // An array with a zero dimension (n x 0: a model without disturbances) holds nothing, however
  // large its other dimensions.
  const std::size_t rank = dims->size / 4;
  bool empty = false;
  for (std::size_t k = 0; k < rank; ++k)
    empty = empty || u32(b, dims->data + 4 * k, swap) == 0;
  std::size_t count = empty ? 0 : per_element;
  for (std::size_t k = 0; k < rank && !empty; ++k) {
    const std::size_t d = u32(b, dims->data + 4 * k, swap);
    if (count > room / d) {
      return make_error(named, "is corrupt: an array declares more elements than its " +
                                   std::to_string(end - begin) + " bytes can hold");
    }
    count *= d;
  }
  if (dense) {
    // libmatio allocates a data element's declared size (a char array's 0xfffffffe bytes).
    while (end - at >= 8) {
      const auto data = tag_at(b, at, end, swap);
      if (!data)
        return make_error(named, "is corrupt: a data element runs past its array");
      at = data->next;
    }
    return {};
  }
  if (!container)
    return {};  // objects, function handles: libmatio's listing allocates only their count
  for (std::size_t k = 0; k < count; ++k) {
    const auto sub = tag_at(b, at, end, swap);
    if (!sub)  // libmatio reads on into whatever follows
      return make_error(named, "is corrupt: an element of a cell or struct runs past its array");
    if (sub->type == kMiMatrix)
      pending.emplace_back(sub->data, sub->data + sub->size);
    at = sub->next;
  }
  return {};
}

Status check_matrix_tree(std::string_view b, const Tag& top, bool swap, const std::string& where) {
  std::vector<std::pair<std::size_t, std::size_t>> pending{{top.data, top.data + top.size}};
  while (!pending.empty()) {
    const auto [begin, end] = pending.back();
    pending.pop_back();
    if (Status s = check_matrix(b, begin, end, swap, pending, where); !s)
      return s;
  }
  return {};
}

}  // namespace

Status check_element_counts(std::string_view element, bool swap, const std::string& where) {
  const auto top = tag_at(element, 0, element.size(), swap);
  if (!top)
    return {};
  if (top->type == kMiMatrix)
    return check_matrix_tree(element, *top, swap, where);
  if (top->type != kMiCompressed)
    return {};
  const auto inflated = inflate_all(element.substr(top->data, top->size));
  if (!inflated)
    return {};
  if (inflated->size() < 8 || u32(*inflated, 0, swap) != kMiMatrix)
    return {};
  // The inner tag may claim more than inflated: libmatio reads what there is, so do we.
  const std::size_t claimed = u32(*inflated, 4, swap);
  const Tag inner{kMiMatrix, 8, std::min<std::size_t>(claimed, inflated->size() - 8), 0};
  return check_matrix_tree(*inflated, inner, swap, where);
}

}  // namespace midaas::lti
