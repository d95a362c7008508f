// Model files: round trips (.mat v5 compressed and uncompressed, v7.3, JSON) and one test per
// kind of bad file, each checking that the message names the file and the problem.
#include "adapt/lti/model_file.hpp"

#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "adapt/lti/example_model.hpp"
#include "adapt/lti/mat_file.hpp"
#include "tests/lti/temp_dir.hpp"

namespace midaas::lti {
namespace {

using test::TempDir;

// Writes double matrices (and anything else) with raw matio, bypassing our writer, so a test
// can build files our writer would refuse to produce.
class RawMat {
 public:
  RawMat(const std::filesystem::path& file, mat_ft version = MAT_FT_MAT5,
         matio_compression compression = MAT_COMPRESSION_ZLIB)
      : mat_(Mat_CreateVer(file.c_str(), nullptr, version)), compression_(compression) {}
  ~RawMat() { close(); }
  bool ok() const { return mat_ != nullptr; }
  void close() {
    if (mat_)
      Mat_Close(mat_);
    mat_ = nullptr;
  }
  void matrix(const char* name, const Eigen::MatrixXd& m) {
    size_t dims[2] = {size_t(m.rows()), size_t(m.cols())};
    write(
        Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(m.data()), 0));
  }
  void complex_matrix(const char* name, const Eigen::MatrixXd& re, const Eigen::MatrixXd& im) {
    size_t dims[2] = {size_t(re.rows()), size_t(re.cols())};
    mat_complex_split_t split{const_cast<double*>(re.data()), const_cast<double*>(im.data())};
    write(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &split, MAT_F_COMPLEX));
  }
  void int32_matrix(const char* name, std::vector<int32_t> values, size_t rows, size_t cols) {
    size_t dims[2] = {rows, cols};
    write(Mat_VarCreate(name, MAT_C_INT32, MAT_T_INT32, 2, dims, values.data(), 0));
  }
  void text(const char* name, const std::string& s) {
    size_t dims[2] = {1, s.size()};
    write(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0));
  }
  // A struct holding a field "A" (what a MATLAB object looks like through libmatio).
  void structure(const char* name) {
    const char* fields[] = {"A", "Ts", nullptr};  // NULL-terminated
    size_t dims[2] = {1, 1};
    matvar_t* st = Mat_VarCreateStruct2(name, 2, dims, fields);
    size_t one[2] = {1, 1};
    double value = 1.0;
    Mat_VarSetStructFieldByName(
        st, "A", 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &value, 0));
    write(st);
  }
  void write(matvar_t* var) {
    ASSERT_NE(var, nullptr);
    ASSERT_EQ(Mat_VarWrite(mat_, var, compression_), 0);
    Mat_VarFree(var);
  }

 private:
  mat_t* mat_;
  matio_compression compression_;
};

StateSpace small_model() {
  StateSpace s;
  s.A.resize(2, 2);
  s.A << -1.0, 2.5, -0.25, -3.0;
  s.B.resize(2, 1);
  s.B << 0.0, 1.0;
  s.C.resize(2, 2);
  s.C << 1.0, 0.0, 0.0, 1.0 / 3.0;
  s.D = Eigen::MatrixXd::Zero(2, 1);
  return s;
}

// Valid B, C, D of small_model(), for tests that put something wrong in place of A.
void write_bcd(RawMat& raw) {
  const StateSpace s = small_model();
  raw.matrix("B", s.B);
  raw.matrix("C", s.C);
  raw.matrix("D", s.D);
}

void write_abcd(RawMat& raw, const StateSpace& s) {
  raw.matrix("A", s.A);
  raw.matrix("B", s.B);
  raw.matrix("C", s.C);
  raw.matrix("D", s.D);
}

// Asserts failure and that the message names the file and contains each fragment.
void expect_error(const Result<StateSpace>& r, const std::filesystem::path& file,
                  std::initializer_list<const char*> fragments) {
  ASSERT_FALSE(r.ok()) << "expected an error for " << file;
  const std::string& msg = r.error().message;
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  for (const char* f : fragments)
    EXPECT_NE(msg.find(f), std::string::npos) << msg;
}

void expect_same(const StateSpace& a, const StateSpace& b) {
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(a.C, b.C);
  EXPECT_EQ(a.D, b.D);
  EXPECT_EQ(a.Ts, b.Ts);
  EXPECT_EQ(a.input_names, b.input_names);
  EXPECT_EQ(a.output_names, b.output_names);
  EXPECT_EQ(a.state_names, b.state_names);
}

TEST(ModelFile, MatRoundTripWithNamesAndTs) {
  TempDir dir;
  StateSpace s = example_flexible_aircraft();
  s.Ts = 0.004;
  ASSERT_TRUE(write_model(s, dir / "m.mat").ok());
  auto back = read_model(dir / "m.mat");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same(*back, s);
}

TEST(ModelFile, JsonRoundTripIsExact) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  ASSERT_TRUE(write_model(s, dir / "m.json").ok());
  auto back = read_model(dir / "m.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same(*back, s);
}

TEST(ModelFile, ReadsUncompressedV5AndIgnoresOtherVariables) {
  TempDir dir;
  const auto file = dir / "v5.mat";
  {
    RawMat raw(file, MAT_FT_MAT5, MAT_COMPRESSION_NONE);
    raw.text("note", "exported by hand");
    write_abcd(raw, small_model());
    raw.matrix("Ts", Eigen::MatrixXd::Constant(1, 1, 0.01));
    raw.structure("extra");
  }
  auto r = read_model(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->A, small_model().A);
  EXPECT_EQ(r->Ts, 0.01);
}

// An n x 0 variable holds nothing, however large n: it was refused as "corrupt: declares more
// elements than its bytes can hold" (a model without disturbances, Bw n x 0 and Dw p x 0, as
// scipy and MATLAB write it; found by the foreign-model trial).
TEST(ModelFile, ReadsEmptyVariablesWithALargeDimension) {
  TempDir dir;
  for (const auto compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    const auto file = dir / "empty.mat";
    {
      RawMat raw(file, MAT_FT_MAT5, compression);
      write_abcd(raw, small_model());
      raw.matrix("notes", Eigen::MatrixXd(20, 0));
      raw.matrix("Bw", Eigen::MatrixXd(small_model().states(), 0));
      raw.matrix("Dw", Eigen::MatrixXd(small_model().outputs(), 0));
    }
    auto r = read_model(file);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->A, small_model().A);
    auto w = read_disturbances(file, *r);
    ASSERT_TRUE(w.ok()) << w.error().message;
    EXPECT_EQ(w->count(), 0);
  }
}

TEST(ModelFile, ReadsV73HdfFile) {
  TempDir dir;
  const auto file = dir / "v73.mat";
  {
    RawMat raw(file, MAT_FT_MAT73);
    if (!raw.ok())
      GTEST_SKIP() << "this libmatio cannot write v7.3 (no HDF5 support)";
    write_abcd(raw, small_model());
  }
  auto r = read_model(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->C, small_model().C);
}

TEST(ModelFileErrors, MissingVariable) {
  TempDir dir;
  const auto file = dir / "no_d.mat";
  {
    RawMat raw(file);
    raw.matrix("A", small_model().A);
    raw.matrix("B", small_model().B);
    raw.matrix("C", small_model().C);
  }
  expect_error(read_model(file), file, {"missing variable(s) D", "ssdata"});
}

TEST(ModelFileErrors, MatlabSsObjectStoredAsStruct) {
  TempDir dir;
  const auto file = dir / "ss.mat";
  {
    RawMat raw(file);
    raw.structure("sys");
  }
  expect_error(read_model(file), file,
               {"'sys'", "ss/tf object cannot be read",
                "[A,B,C,D] = ssdata(sys); save('m.mat','A','B','C','D')"});
}

TEST(ModelFileErrors, WrongShapes) {
  TempDir dir;
  StateSpace s = small_model();
  s.B = Eigen::MatrixXd::Ones(3, 1);
  const auto file = dir / "shape.mat";
  {
    RawMat raw(file);
    write_abcd(raw, s);
  }
  expect_error(read_model(file), file, {"B has 3 rows but A is 2 x 2"});

  s = small_model();
  s.A = Eigen::MatrixXd::Ones(2, 3);
  const auto square = dir / "square.mat";
  {
    RawMat raw(square);
    write_abcd(raw, s);
  }
  expect_error(read_model(square), square, {"A must be square, it is 2 x 3"});
}

TEST(ModelFileErrors, NanAndInf) {
  TempDir dir;
  StateSpace s = small_model();
  s.A(1, 0) = std::numeric_limits<double>::quiet_NaN();
  const auto file = dir / "nan.mat";
  {
    RawMat raw(file);
    write_abcd(raw, s);
  }
  expect_error(read_model(file), file, {"A(2,1) is nan"});
  s = small_model();
  s.D(1, 0) = std::numeric_limits<double>::infinity();
  const auto inf = dir / "inf.mat";
  {
    RawMat raw(inf);
    write_abcd(raw, s);
  }
  expect_error(read_model(inf), inf, {"D(2,1) is inf"});
  // Finite but beyond what the solvers can square: every pole came out as 0, with no error.
  s = small_model();
  s.B(1, 0) = 3e300;
  const auto huge = dir / "huge.mat";
  {
    RawMat raw(huge);
    write_abcd(raw, s);
  }
  expect_error(read_model(huge), huge, {"B(2,1) is 3e+300", "rescale"});
}

TEST(ModelFileErrors, TruncatedFile) {
  TempDir dir;
  const auto file = dir / "cut.mat";
  ASSERT_TRUE(write_model(example_flexible_aircraft(), file).ok());
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size - 40);
  expect_error(read_model(file), file, {"truncated"});
  std::filesystem::resize_file(file, 100);  // inside the header
  expect_error(read_model(file), file, {"shorter than the 128-byte MAT-file header"});
}

TEST(ModelFileErrors, NotAMatFile) {
  TempDir dir;
  const auto file = dir / "garbage.mat";
  {
    std::ofstream out(file, std::ios::binary);
    for (int k = 0; k < 4096; ++k)
      out.put(static_cast<char>((k * 7919) % 251));
  }
  expect_error(read_model(file), file, {"not a MATLAB v5/v7/v7.3 .mat file"});
  const auto empty = dir / "empty.mat";
  std::ofstream{empty};
  expect_error(read_model(empty), empty, {"is empty"});
  expect_error(read_model(dir / "absent.mat"), dir / "absent.mat", {"no such file"});
  expect_error(read_model(dir / "model.txt"), dir / "model.txt", {"unknown model file extension"});
}

TEST(ModelFileErrors, ComplexMatrix) {
  TempDir dir;
  const auto file = dir / "complex.mat";
  {
    RawMat raw(file);
    raw.complex_matrix("A", small_model().A, Eigen::MatrixXd::Ones(2, 2));
    write_bcd(raw);
  }
  expect_error(read_model(file), file, {"variable 'A'", "complex"});
}

TEST(ModelFileErrors, NonDoubleMatrix) {
  TempDir dir;
  const auto file = dir / "int.mat";
  {
    RawMat raw(file);
    raw.int32_matrix("A", {-1, 0, 2, -3}, 2, 2);
    write_bcd(raw);
  }
  expect_error(read_model(file), file, {"variable 'A'", "int32", "expected a real double"});
}

TEST(ModelFileErrors, CharOrStructInPlaceOfA) {
  TempDir dir;
  const auto file = dir / "char.mat";
  {
    RawMat raw(file);
    raw.text("A", "not a matrix");
    write_bcd(raw);
  }
  expect_error(read_model(file), file, {"variable 'A'", "char array"});
  const auto st = dir / "struct.mat";
  {
    RawMat raw(st);
    raw.structure("A");
    write_bcd(raw);
  }
  expect_error(read_model(st), st, {"variable 'A'", "struct"});
}

TEST(ModelFileErrors, BadTsAndNames) {
  TempDir dir;
  const auto file = dir / "ts.mat";
  {
    RawMat raw(file);
    write_abcd(raw, small_model());
    raw.matrix("Ts", Eigen::MatrixXd::Ones(1, 2));
  }
  expect_error(read_model(file), file, {"variable 'Ts'", "expected a scalar"});
  const auto names = dir / "names.mat";
  {
    auto w = MatFileWriter::create(names);
    ASSERT_TRUE(w.ok());
    const StateSpace s = small_model();
    ASSERT_TRUE(w->matrix("A", s.A).ok());
    ASSERT_TRUE(w->matrix("B", s.B).ok());
    ASSERT_TRUE(w->matrix("C", s.C).ok());
    ASSERT_TRUE(w->matrix("D", s.D).ok());
    ASSERT_TRUE(w->strings("input_names", {"u1", "u2"}).ok());
    ASSERT_TRUE(w->close().ok());
  }
  expect_error(read_model(names), names, {"input_names has 2 entries but the model has 1 inputs"});
}

TEST(ModelFileErrors, JsonProblemsNameTheField) {
  TempDir dir;
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const auto a = write("ragged.json", R"({"A": [[1, 2], [3]], "B": [[1],[0]], "C": [[1, 0]],
                                          "D": [[0]]})");
  expect_error(read_model(a), a, {"field \"A\"", "row 2 has 1 entries"});
  const auto b = write("missing.json", R"({"A": [[1]], "B": [[1]], "C": [[1]]})");
  expect_error(read_model(b), b, {"missing field \"D\""});
  const auto c = write("text.json", R"({"A": [[1]], "B": [["x"]], "C": [[1]], "D": [[0]]})");
  expect_error(read_model(c), c, {"field \"B\"", "not a number"});
  const auto d = write("shape.json", R"({"A": [[1]], "B": [[1]], "C": [[1, 2]], "D": [[0]]})");
  expect_error(read_model(d), d, {"C has 2 columns"});
  const auto e = write("broken.json", R"({"A": [[1]], )");
  expect_error(read_model(e), e, {"not valid JSON"});
  const auto f = write("ts.json", R"({"A": [[1]], "B": [[1]], "C": [[1]], "D": [[0]], "Ts": -1})");
  expect_error(read_model(f), f, {"Ts is -1"});
  const auto g = write("empty_b.json", R"({"A": [[-1]], "B": [], "C": [[1]], "D": []})");
  auto ok = read_model(g);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->inputs(), 0);
  EXPECT_EQ(ok->D.rows(), 1);
}

}  // namespace
}  // namespace midaas::lti
