#include "adapt/lti/mat_file.hpp"

#include <matio.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string_view>

#include "adapt/lti/mat_element_check.hpp"

namespace midaas::lti {
namespace {

// matio reports problems through a global log callback (default: stderr). Route its messages
// into a thread-local buffer so they can be appended to our errors instead of being printed.
thread_local std::string matio_last_message;

void matio_log(int /*level*/, char* message) {
  matio_last_message = message ? message : "";
}

void install_matio_log() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("midaas", &matio_log); });
}

std::string matio_reason() {
  if (matio_last_message.empty())
    return "";
  std::string r = " (libmatio: " + matio_last_message + ")";
  matio_last_message.clear();
  return r;
}

const char* class_name(matio_classes c) {
  switch (c) {
    case MAT_C_CELL:
      return "a cell array";
    case MAT_C_STRUCT:
      return "a struct";
    case MAT_C_OBJECT:
      return "a MATLAB class object";
    case MAT_C_CHAR:
      return "a char array";
    case MAT_C_SPARSE:
      return "a sparse matrix";
    case MAT_C_FUNCTION:
      return "a function handle";
    case MAT_C_OPAQUE:
      return "an opaque MATLAB object";
    case MAT_C_DOUBLE:
      return "double";
    case MAT_C_SINGLE:
      return "single";
    case MAT_C_INT8:
      return "int8";
    case MAT_C_UINT8:
      return "uint8";
    case MAT_C_INT16:
      return "int16";
    case MAT_C_UINT16:
      return "uint16";
    case MAT_C_INT32:
      return "int32";
    case MAT_C_UINT32:
      return "uint32";
    case MAT_C_INT64:
      return "int64";
    case MAT_C_UINT64:
      return "uint64";
    default:
      return "of an unknown class";
  }
}

bool is_numeric(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

template <class T>
void copy_as_double(const void* data, Eigen::MatrixXd& out) {
  const T* p = static_cast<const T*>(data);
  for (Eigen::Index k = 0; k < out.size(); ++k)
    out.data()[k] = static_cast<double>(p[k]);
}

struct VarInfo {
  std::string name;
  matio_classes class_type = MAT_C_EMPTY;
  bool complex = false;
  std::vector<size_t> dims;
};

std::string dims_text(const std::vector<size_t>& dims) {
  std::string s;
  for (size_t k = 0; k < dims.size(); ++k)
    s += (k ? " x " : "") + std::to_string(dims[k]);
  return s;
}

uint32_t read_u32(const unsigned char* p, bool swap) {
  uint32_t v = 0;
  std::memcpy(&v, p, 4);
  return swap ? __builtin_bswap32(v) : v;
}

// Checks the 128-byte header and walks the top-level data elements of a v5/v7 file so that a
// truncated file is reported as such (libmatio would just stop listing variables).
Status check_container(const std::filesystem::path& file, bool& is_v73, bool& has_subsystem) {
  const std::string where = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    return make_error(where, "no such file");
  if (std::filesystem::is_directory(file, ec))
    return make_error(where, "is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in)
    return make_error(where, "cannot be opened for reading");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty())
    return make_error(where, "is empty (not a MATLAB .mat file)");
  if (bytes.size() < 128) {
    return make_error(where, "is " + std::to_string(bytes.size()) +
                                 " bytes, shorter than the 128-byte MAT-file header: truncated "
                                 "or not a MATLAB .mat file");
  }
  // libmatio takes the format from the version field (0x0200: HDF5), not from the text: a
  // "MATLAB 7.3" text over a v5 version is read as v5, and must be checked as one.
  const auto* h = reinterpret_cast<const unsigned char*>(bytes.data());
  is_v73 = (h[124] == 0x00 && h[125] == 0x02) || (h[124] == 0x02 && h[125] == 0x00);
  if (is_v73 && bytes.rfind("MATLAB 7.3 MAT-file", 0) == 0)
    return {};
  is_v73 = false;
  if (bytes.rfind("MATLAB 5.0 MAT-file", 0) != 0 && bytes.rfind("MATLAB 7.3 MAT-file", 0) != 0) {
    return make_error(where,
                      "is not a MATLAB v5/v7/v7.3 .mat file (its header does not start with "
                      "'MATLAB 5.0 MAT-file' or 'MATLAB 7.3 MAT-file'; v4 files are not read)");
  }
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  // Bytes 116..123 give the offset of MATLAB's subsystem data, which exists only when the file
  // holds class objects (ss, tf, table, ...); unused it is all zeros or all blanks.
  has_subsystem = false;
  for (int k = 116; k < 124; ++k)
    has_subsystem = has_subsystem || (u[k] != 0 && u[k] != ' ');
  bool swap = false;
  if (u[126] == 'I' && u[127] == 'M') {
    swap = false;  // written little-endian, as read here
  } else if (u[126] == 'M' && u[127] == 'I') {
    swap = true;
  } else {
    return make_error(where, "has a corrupt MAT-file header (no endian indicator 'IM'/'MI')");
  }
  size_t offset = 128;
  for (int index = 1; offset < bytes.size(); ++index) {
    if (bytes.size() - offset < 8) {
      return make_error(where, "is truncated: " + std::to_string(bytes.size() - offset) +
                                   " stray bytes after variable " + std::to_string(index - 1));
    }
    uint32_t type = read_u32(u + offset, swap);
    uint64_t nbytes = read_u32(u + offset + 4, swap);
    uint64_t size = 8 + nbytes;
    if ((type >> 16) != 0) {  // small data element: 4-byte payload inside the tag
      size = 8;
      type &= 0xffff;
    } else if (type != 15) {  // uncompressed elements are padded to 8 bytes
      size = (size + 7) / 8 * 8;
    }
    if (type != 14 && type != 15) {
      return make_error(where, "is corrupt: top-level element " + std::to_string(index) +
                                   " at byte " + std::to_string(offset) + " has data type " +
                                   std::to_string(type) +
                                   " (expected a matrix or compressed "
                                   "variable)");
    }
    if (offset + size > bytes.size() && !(type == 14 && offset + 8 + nbytes == bytes.size())) {
      return make_error(where, "is truncated: variable " + std::to_string(index) + " needs bytes " +
                                   std::to_string(offset) + ".." +
                                   std::to_string(offset + 8 + nbytes) + " but the file has " +
                                   std::to_string(bytes.size()) + " bytes");
    }
    const std::string_view element = std::string_view(bytes).substr(offset, size);
    if (Status st =
            check_element_counts(element, swap, where + ": variable " + std::to_string(index));
        !st)
      return st;
    offset += size;
  }
  return {};
}

struct MatHandle {
  mat_t* mat = nullptr;
  ~MatHandle() {
    if (mat)
      Mat_Close(mat);
  }
};

struct VarHandle {
  matvar_t* var = nullptr;
  explicit VarHandle(matvar_t* v) : var(v) {}
  VarHandle(const VarHandle&) = delete;
  VarHandle& operator=(const VarHandle&) = delete;
  ~VarHandle() {
    if (var)
      Mat_VarFree(var);
  }
};

// Text of a char variable: UTF-8/ASCII bytes, or UTF-16 code units (BMP only) re-encoded.
// `max_elements`: what the file can hold (MatFileReader::Impl); dimensions beyond it, or beyond
// the data libmatio read, are a corrupt file, not an allocation or a read past the buffer.
Result<std::vector<std::string>> char_rows(const matvar_t* v, const std::string& where,
                                           std::uintmax_t max_elements) {
  if (v->rank != 2)
    return make_error(where, "char array must be 2-D");
  const size_t rows = v->dims[0];
  const size_t cols = v->dims[1];
  if (rows > max_elements || (cols != 0 && rows > max_elements / cols)) {
    return make_error(where, "char array declares " + std::to_string(rows) + " x " +
                                 std::to_string(cols) + " characters, more than the file holds");
  }
  if (rows * cols == 0)
    return std::vector<std::string>(rows);
  const size_t unit =
      v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_INT16 || v->data_type == MAT_T_UTF16
          ? 2
          : 1;
  if (!v->data || v->nbytes < rows * cols * unit)
    return make_error(where, "char array has less data than its dimensions (truncated or corrupt)");
  std::vector<std::string> out(rows);
  for (size_t r = 0; r < rows; ++r) {
    std::string& s = out[r];
    for (size_t c = 0; c < cols; ++c) {
      const size_t k = r + c * rows;  // column-major
      uint32_t code = 0;
      switch (v->data_type) {
        case MAT_T_UINT8:
        case MAT_T_INT8:
        case MAT_T_UTF8:
          code = static_cast<const unsigned char*>(v->data)[k];
          s.push_back(static_cast<char>(code));
          continue;
        case MAT_T_UINT16:
        case MAT_T_INT16:
        case MAT_T_UTF16:
          code = static_cast<const uint16_t*>(v->data)[k];
          break;
        default:
          return make_error(where, "char array has an unsupported storage type");
      }
      if (code < 0x80) {
        s.push_back(static_cast<char>(code));
      } else if (code < 0x800) {
        s.push_back(static_cast<char>(0xC0 | (code >> 6)));
        s.push_back(static_cast<char>(0x80 | (code & 0x3F)));
      } else {
        s.push_back(static_cast<char>(0xE0 | (code >> 12)));
        s.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
        s.push_back(static_cast<char>(0x80 | (code & 0x3F)));
      }
    }
    // A char matrix pads shorter rows with blanks.
    if (rows > 1)
      s.erase(s.find_last_not_of(' ') + 1);
  }
  return out;
}

}  // namespace

struct MatFileReader::Impl {
  std::filesystem::path path;
  MatHandle handle;
  std::vector<VarInfo> vars;
  bool has_subsystem = false;
  std::uintmax_t file_bytes = 0;

  const VarInfo* find(const std::string& name) const {
    for (const VarInfo& v : vars) {
      if (v.name == name)
        return &v;
    }
    return nullptr;
  }
  std::string where(const std::string& name) const {
    return path.string() + ": variable '" + name + "'";
  }
  Result<const VarInfo*> require(const std::string& name) const {
    const VarInfo* info = find(name);
    if (!info)
      return make_error(path.string(), "has no variable '" + name + "'");
    return info;
  }
  // A variable's dimensions are the file's word, and libmatio allocates them before it reads:
  // they must fit in what the file can hold (zlib inflates at most 1032:1; one byte an element
  // is the smallest class), or a few lying bytes cost gigabytes.
  std::uintmax_t max_elements() const {
    constexpr std::uintmax_t kMaxInflation = 1032;
    return kMaxInflation * file_bytes;
  }
  Status fits_in_file(const VarInfo& info, const std::string& name) const {
    std::uintmax_t elements = 1;
    for (size_t d : info.dims) {
      if (d != 0 && elements > max_elements() / d) {
        return make_error(where(name), "declares " + dims_text(info.dims) +
                                           " elements, more than a file of " +
                                           std::to_string(file_bytes) + " bytes can hold");
      }
      elements *= d;
    }
    return {};
  }
};

Result<MatFileReader> MatFileReader::open(const std::filesystem::path& file) {
  install_matio_log();
  bool is_v73 = false;
  bool has_subsystem = false;
  if (Status s = check_container(file, is_v73, has_subsystem); !s)
    return s.error();
  auto impl = std::make_unique<Impl>();
  impl->path = file;
  impl->has_subsystem = has_subsystem;
  std::error_code ec;
  impl->file_bytes = std::filesystem::file_size(file, ec);
  impl->handle.mat = Mat_Open(file.c_str(), MAT_ACC_RDONLY);
  if (!impl->handle.mat) {
    if (is_v73) {
      return make_error(file.string(),
                        "is a MAT v7.3 (HDF5) file that libmatio could not open (it may lack "
                        "HDF5 support or the file is damaged); save it with "
                        "save(..., '-v7') instead" +
                            matio_reason());
    }
    return make_error(file.string(), "libmatio could not open it as a .mat file" + matio_reason());
  }
  while (matvar_t* raw = Mat_VarReadNextInfo(impl->handle.mat)) {
    VarHandle v(raw);
    VarInfo info;
    info.name = raw->name ? raw->name : "";
    info.class_type = raw->class_type;
    info.complex = raw->isComplex != 0;
    for (int k = 0; k < raw->rank; ++k)
      info.dims.push_back(raw->dims[k]);
    impl->vars.push_back(std::move(info));
  }
  matio_last_message.clear();
  return MatFileReader(std::move(impl));
}

MatFileReader::MatFileReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MatFileReader::~MatFileReader() = default;
MatFileReader::MatFileReader(MatFileReader&&) noexcept = default;
MatFileReader& MatFileReader::operator=(MatFileReader&&) noexcept = default;

bool MatFileReader::has_matlab_objects() const {
  if (impl_->has_subsystem)
    return true;
  for (const VarInfo& v : impl_->vars) {
    if (v.class_type == MAT_C_OBJECT || v.class_type == MAT_C_OPAQUE ||
        v.class_type == MAT_C_FUNCTION) {
      return true;
    }
  }
  return false;
}

bool MatFileReader::has(const std::string& name) const {
  return impl_->find(name) != nullptr;
}

const std::filesystem::path& MatFileReader::path() const {
  return impl_->path;
}

std::vector<MatFileReader::Variable> MatFileReader::variables() const {
  std::vector<Variable> out;
  for (const VarInfo& v : impl_->vars) {
    out.push_back(Variable{v.name, class_name(v.class_type), v.dims,
                           v.class_type == MAT_C_OBJECT || v.class_type == MAT_C_OPAQUE ||
                               v.class_type == MAT_C_FUNCTION,
                           is_numeric(v.class_type), v.complex});
  }
  return out;
}

Result<Eigen::MatrixXd> MatFileReader::matrix(const std::string& name) const {
  Result<const VarInfo*> found = impl_->require(name);
  if (!found)
    return found.error();
  const VarInfo& info = **found;
  const std::string where = impl_->where(name);
  if (!is_numeric(info.class_type)) {
    return make_error(where, std::string("is ") + class_name(info.class_type) +
                                 ", expected a real double matrix");
  }
  if (info.complex)
    return make_error(where, "is complex, expected a real double matrix");
  if (info.dims.size() != 2) {
    return make_error(where, "is " + dims_text(info.dims) + ", expected a 2-D matrix");
  }
  if (Status fits = impl_->fits_in_file(info, name); !fits)
    return fits.error();
  VarHandle v(Mat_VarRead(impl_->handle.mat, name.c_str()));
  if (!v.var) {
    return make_error(where, "could not be read (truncated or corrupt data)" + matio_reason());
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(info.dims[0]),
                      static_cast<Eigen::Index>(info.dims[1]));
  if (out.size() == 0)
    return out;
  if (!v.var->data || v.var->data_size == 0 ||
      v.var->nbytes / v.var->data_size < static_cast<size_t>(out.size()))
    return make_error(where, "has less data than its dimensions (truncated or corrupt)");
  switch (v.var->class_type) {
    case MAT_C_DOUBLE:
      copy_as_double<double>(v.var->data, out);
      break;
    case MAT_C_SINGLE:
      copy_as_double<float>(v.var->data, out);
      break;
    case MAT_C_INT8:
      copy_as_double<int8_t>(v.var->data, out);
      break;
    case MAT_C_UINT8:
      copy_as_double<uint8_t>(v.var->data, out);
      break;
    case MAT_C_INT16:
      copy_as_double<int16_t>(v.var->data, out);
      break;
    case MAT_C_UINT16:
      copy_as_double<uint16_t>(v.var->data, out);
      break;
    case MAT_C_INT32:
      copy_as_double<int32_t>(v.var->data, out);
      break;
    case MAT_C_UINT32:
      copy_as_double<uint32_t>(v.var->data, out);
      break;
    case MAT_C_INT64:
      copy_as_double<int64_t>(v.var->data, out);
      break;
    case MAT_C_UINT64:
      copy_as_double<uint64_t>(v.var->data, out);
      break;
    default:
      return make_error(where, "has an unsupported numeric class");
  }
  return out;
}

Result<double> MatFileReader::scalar(const std::string& name) const {
  Result<Eigen::MatrixXd> m = matrix(name);
  if (!m)
    return m.error();
  if (m->rows() != 1 || m->cols() != 1) {
    return make_error(impl_->where(name), "is " + std::to_string(m->rows()) + " x " +
                                              std::to_string(m->cols()) + ", expected a scalar");
  }
  return (*m)(0, 0);
}

Result<std::vector<std::string>> MatFileReader::strings(const std::string& name) const {
  Result<const VarInfo*> found = impl_->require(name);
  if (!found)
    return found.error();
  const VarInfo& info = **found;
  const std::string where = impl_->where(name);
  if (info.class_type != MAT_C_CELL && info.class_type != MAT_C_CHAR) {
    return make_error(where, std::string("is ") + class_name(info.class_type) +
                                 ", expected a cell array of strings");
  }
  if (Status fits = impl_->fits_in_file(info, name); !fits)
    return fits.error();
  VarHandle v(Mat_VarRead(impl_->handle.mat, name.c_str()));
  if (!v.var) {
    return make_error(where, "could not be read (truncated or corrupt data)" + matio_reason());
  }
  if (info.class_type == MAT_C_CHAR)
    return char_rows(v.var, where, impl_->max_elements());
  std::vector<std::string> out;
  const size_t count = v.var->nbytes / std::max<size_t>(v.var->data_size, 1);
  for (size_t k = 0; k < count; ++k) {
    const matvar_t* cell = Mat_VarGetCell(v.var, static_cast<int>(k));
    const std::string cell_where = where + " cell " + std::to_string(k + 1);
    if (!cell)
      return make_error(cell_where, "is missing");
    if (cell->class_type != MAT_C_CHAR) {
      // MATLAB stores '' as an empty double in some versions.
      size_t elements = 1;
      for (int d = 0; d < cell->rank; ++d)
        elements *= cell->dims[d];
      if (elements == 0) {
        out.emplace_back();
        continue;
      }
      return make_error(cell_where,
                        std::string("is ") + class_name(cell->class_type) + ", expected a string");
    }
    Result<std::vector<std::string>> rows = char_rows(cell, cell_where, impl_->max_elements());
    if (!rows)
      return rows.error();
    if (rows->size() > 1)
      return make_error(cell_where, "is a multi-row char array");
    out.push_back(rows->empty() ? std::string() : rows->front());
  }
  return out;
}

struct MatFileWriter::Impl {
  std::filesystem::path path;
  mat_t* mat = nullptr;
  ~Impl() {
    if (mat)
      Mat_Close(mat);
  }
  Status write(matvar_t* var, const std::string& name) {
    if (!mat)
      return make_error(path.string(), "writer is closed");
    if (!var)
      return make_error(path.string(), "cannot create variable '" + name + "'");
    const int rc = Mat_VarWrite(mat, var, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(var);
    if (rc != 0) {
      return make_error(path.string(), "writing variable '" + name + "' failed" + matio_reason());
    }
    return {};
  }
};

Result<MatFileWriter> MatFileWriter::create(const std::filesystem::path& file) {
  install_matio_log();
  auto impl = std::make_unique<Impl>();
  impl->path = file;
  impl->mat = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  if (!impl->mat) {
    return make_error(file.string(), "cannot be created for writing" + matio_reason());
  }
  return MatFileWriter(std::move(impl));
}

MatFileWriter::MatFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MatFileWriter::~MatFileWriter() = default;
MatFileWriter::MatFileWriter(MatFileWriter&&) noexcept = default;
MatFileWriter& MatFileWriter::operator=(MatFileWriter&&) noexcept = default;

Status MatFileWriter::matrix(const std::string& name, const Eigen::MatrixXd& value) {
  size_t dims[2] = {static_cast<size_t>(value.rows()), static_cast<size_t>(value.cols())};
  // matio copies the data (no MAT_F_DONT_COPY_DATA), so a const_cast is safe here.
  matvar_t* var = Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                const_cast<double*>(value.data()), 0);
  return impl_->write(var, name);
}

Status MatFileWriter::scalar(const std::string& name, double value) {
  return matrix(name, Eigen::MatrixXd::Constant(1, 1, value));
}

Status MatFileWriter::strings(const std::string& name, const std::vector<std::string>& value) {
  size_t dims[2] = {1, value.size()};
  matvar_t* cell = Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
  if (!cell)
    return make_error(impl_->path.string(), "cannot create variable '" + name + "'");
  for (size_t k = 0; k < value.size(); ++k) {
    size_t sdims[2] = {1, value[k].size()};
    matvar_t* str = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, sdims,
                                  const_cast<char*>(value[k].data()), 0);
    Mat_VarSetCell(cell, static_cast<int>(k), str);
  }
  return impl_->write(cell, name);
}

Status MatFileWriter::close() {
  if (!impl_->mat)
    return {};
  const int rc = Mat_Close(impl_->mat);
  impl_->mat = nullptr;
  if (rc != 0)
    return make_error(impl_->path.string(), "closing failed" + matio_reason());
  return {};
}

}  // namespace midaas::lti
