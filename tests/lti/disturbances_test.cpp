// What a model file declares beside A B C D: disturbance inputs (Bw, Dw, disturbance_names) and
// rigid-body output directions (rigid_outputs). Each round trips through both file formats,
// absent means none, and every malformed declaration is an error naming the file and the
// variable. Also the input-append helpers d2c and the synthesis rely on.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "adapt/lti/discretize.hpp"
#include "adapt/lti/example_model.hpp"
#include "adapt/lti/mat_file.hpp"
#include "adapt/lti/model_file.hpp"
#include "tests/lti/temp_dir.hpp"

namespace midaas::lti {
namespace {

using test::TempDir;

Disturbances gusts_for(const StateSpace& s) {
  Disturbances w;
  w.Bw = Eigen::MatrixXd::Random(s.states(), 2);
  w.Dw = Eigen::MatrixXd::Random(s.outputs(), 2);
  w.names = {"gust_v", "gust_w"};
  return w;
}

void expect_same(const Disturbances& a, const Disturbances& b) {
  EXPECT_EQ(a.Bw, b.Bw);
  EXPECT_EQ(a.Dw, b.Dw);
  EXPECT_EQ(a.names, b.names);
}

TEST(Disturbances, RoundTripThroughMatAndJson) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  const Disturbances w = gusts_for(s);
  for (const char* name : {"m.mat", "m.json"}) {
    ASSERT_TRUE(write_model(s, dir / name, w).ok()) << name;
    auto model = read_model(dir / name);
    ASSERT_TRUE(model.ok()) << model.error().message;
    EXPECT_EQ(model->B, s.B) << "the disturbances are not inputs of the model";
    auto back = read_disturbances(dir / name, *model);
    ASSERT_TRUE(back.ok()) << back.error().message;
    expect_same(*back, w);
  }
}

TEST(Disturbances, AbsentMeansNoneWithTheModelsShapes) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  ASSERT_TRUE(write_model(s, dir / "m.mat").ok());
  auto w = read_disturbances(dir / "m.mat", s);
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_TRUE(w->empty());
  EXPECT_EQ(w->Bw.rows(), s.states());
  EXPECT_EQ(w->Dw.rows(), s.outputs());
}

// x' = -x + u, y = x: for JSON files that add one malformed field to its A B C D.
StateSpace one_state() {
  StateSpace one;
  one.A = -Eigen::MatrixXd::Ones(1, 1);
  one.B = one.C = Eigen::MatrixXd::Ones(1, 1);
  one.D = Eigen::MatrixXd::Zero(1, 1);
  return one;
}

void write_one_state_json(const std::filesystem::path& file, const std::string& extra) {
  std::ofstream(file) << R"({"A": [[-1]], "B": [[1]], "C": [[1]], "D": [[0]], )" << extra << "}";
}

template <class T>
void expect_error(const Result<T>& r, const std::filesystem::path& file,
                  const std::string& fragment) {
  ASSERT_FALSE(r.ok()) << "expected an error for " << file;
  EXPECT_NE(r.error().message.find(file.string()), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
}

TEST(DisturbancesErrors, HalfDeclaredShapeNamesAndNonFinite) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  const Disturbances good = gusts_for(s);
  const auto write = [&](const std::filesystem::path& file, const Eigen::MatrixXd* bw,
                         const Eigen::MatrixXd* dw, std::vector<std::string> names) {
    auto out = MatFileWriter::create(file);
    ASSERT_TRUE(out.ok());
    ASSERT_TRUE(out->matrix("A", s.A).ok());
    ASSERT_TRUE(out->matrix("B", s.B).ok());
    ASSERT_TRUE(out->matrix("C", s.C).ok());
    ASSERT_TRUE(out->matrix("D", s.D).ok());
    if (bw) {
      ASSERT_TRUE(out->matrix("Bw", *bw).ok());
    }
    if (dw) {
      ASSERT_TRUE(out->matrix("Dw", *dw).ok());
    }
    if (!names.empty()) {
      ASSERT_TRUE(out->strings("disturbance_names", names).ok());
    }
    ASSERT_TRUE(out->close().ok());
  };
  write(dir / "half.mat", nullptr, &good.Dw, {});
  expect_error(read_disturbances(dir / "half.mat", s), dir / "half.mat", "Dw without Bw");

  const Eigen::MatrixXd short_dw = good.Dw.topRows(s.outputs() - 1);
  write(dir / "shape.mat", &good.Bw, &short_dw, {});
  expect_error(read_disturbances(dir / "shape.mat", s), dir / "shape.mat",
               "(Bw must be n x q, Dw p x q)");

  write(dir / "names.mat", &good.Bw, &good.Dw, {"gust_w"});
  expect_error(read_disturbances(dir / "names.mat", s), dir / "names.mat",
               "disturbance_names has 1 entries but the model has 2 disturbances");

  Eigen::MatrixXd nan_bw = good.Bw;
  nan_bw(1, 0) = std::numeric_limits<double>::quiet_NaN();
  write(dir / "nan.mat", &nan_bw, &good.Dw, {});
  expect_error(read_disturbances(dir / "nan.mat", s), dir / "nan.mat", "Bw(2,1) is nan");

  write(dir / "names_only.mat", nullptr, nullptr, {"gust_w"});
  expect_error(read_disturbances(dir / "names_only.mat", s), dir / "names_only.mat",
               "disturbance_names without Bw and Dw");
}

TEST(DisturbancesErrors, JsonHalfDeclaredEmptyDwAndBadEntries) {
  TempDir dir;
  const StateSpace one = one_state();
  const auto check = [&](const char* name, const std::string& extra, const std::string& why) {
    write_one_state_json(dir / name, extra);
    expect_error(read_disturbances(dir / name, one), dir / name, why);
  };
  check("bw_only.json", R"("Bw": [[1]])", "Bw without Dw");
  // A Bw whose Dw has no columns is half declared too, not "no disturbances".
  check("empty_dw.json", R"("Bw": [[5, 6]], "Dw": [])", "(Bw must be n x q, Dw p x q)");
  check("entry.json", R"("Bw": [[1]], "Dw": [["x"]])", "field \"Dw\"");
  check("names.json", R"("Bw": [[1]], "Dw": [[2]], "disturbance_names": ["w", 3])",
        "field \"disturbance_names\" has a non-string entry 3");
  EXPECT_FALSE(write_model(one, dir / "w.json", {Eigen::MatrixXd::Ones(1, 2), {}, {}}).ok())
      << "a Bw without Dw columns must not be written as no disturbances";
}

TEST(Disturbances, AppendedAsInputsAndSplitBackThroughD2c) {
  StateSpace s = example_flexible_aircraft();
  const Disturbances w = gusts_for(s);
  const StateSpace with = with_disturbance_inputs(s, w);
  ASSERT_EQ(with.inputs(), s.inputs() + 2);
  EXPECT_EQ(with.B.rightCols(2), w.Bw);
  EXPECT_EQ(with.D.rightCols(2), w.Dw);
  if (!s.input_names.empty()) {
    EXPECT_EQ(with.input_names.back(), "gust_w");
  }
  // Sampled and converted back as one model, the disturbances come back where they were.
  auto d = c2d(with, 0.004);
  ASSERT_TRUE(d.ok()) << d.error().message;
  auto c = d2c(*d);
  ASSERT_TRUE(c.ok()) << c.error().message;
  Disturbances back;
  ASSERT_TRUE(split_disturbance_inputs(*c, s.inputs(), back).ok());
  EXPECT_EQ(c->inputs(), s.inputs());
  if (!s.input_names.empty()) {
    EXPECT_EQ(back.names, w.names);
  }
  EXPECT_LT((back.Bw - w.Bw).norm(), 1e-8 * w.Bw.norm());
  EXPECT_LT((back.Dw - w.Dw).norm(), 1e-12 * w.Dw.norm());
  EXPECT_LT((c->B - s.B).norm(), 1e-8 * s.B.norm());
}

TEST(Disturbances, UnnamedInputsStayUnnamedAndTheSplitChecksTheCount) {
  StateSpace s = example_flexible_aircraft();
  s.input_names.clear();
  Disturbances w = gusts_for(s);
  w.names.clear();
  StateSpace with = with_disturbance_inputs(s, w);
  EXPECT_TRUE(with.input_names.empty());
  EXPECT_TRUE(validate(with, "appended").ok());
  EXPECT_EQ(disturbance_name(w, 1), "disturbance 2");
  Disturbances back;
  EXPECT_FALSE(split_disturbance_inputs(with, with.inputs() + 1, back).ok());
  ASSERT_TRUE(split_disturbance_inputs(with, s.inputs(), back).ok());
  EXPECT_EQ(back.Dw, w.Dw);
  EXPECT_TRUE(back.names.empty());
}

TEST(RigidOutputs, RoundTripThroughMatAndJsonBesideTheDisturbances) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  const Eigen::MatrixXd r = Eigen::MatrixXd::Random(s.outputs(), 4);
  Disturbances w;
  w.Bw = Eigen::MatrixXd::Random(s.states(), 1);
  w.Dw = Eigen::MatrixXd::Random(s.outputs(), 1);
  for (const char* name : {"m.mat", "m.json"}) {
    ASSERT_TRUE(write_model(s, dir / name, w, r).ok()) << name;
    auto model = read_model(dir / name);
    ASSERT_TRUE(model.ok()) << model.error().message;
    auto back = read_rigid_outputs(dir / name, *model);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(*back, r) << name;
    auto dist = read_disturbances(dir / name, *model);
    ASSERT_TRUE(dist.ok()) << dist.error().message;
    EXPECT_EQ(dist->Dw, w.Dw) << name;
  }
}

TEST(RigidOutputs, AbsentMeansNoneOverTheModelsOutputs) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  for (const char* name : {"m.mat", "m.json"}) {
    ASSERT_TRUE(write_model(s, dir / name).ok());
    auto r = read_rigid_outputs(dir / name, s);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->rows(), s.outputs());
    EXPECT_EQ(r->cols(), 0);
  }
}

TEST(RigidOutputsErrors, WrongRowsNonFiniteAndBadJson) {
  TempDir dir;
  const StateSpace s = example_flexible_aircraft();
  const auto write_mat = [&](const std::filesystem::path& file, const Eigen::MatrixXd& r) {
    auto out = MatFileWriter::create(file);
    ASSERT_TRUE(out.ok());
    for (auto [name, m] : {std::pair{"A", &s.A}, std::pair{"B", &s.B}, std::pair{"C", &s.C},
                           std::pair{"D", &s.D}, std::pair{"rigid_outputs", &r}}) {
      ASSERT_TRUE(out->matrix(name, *m).ok());
    }
    ASSERT_TRUE(out->close().ok());
  };
  write_mat(dir / "rows.mat", Eigen::MatrixXd::Ones(s.outputs() - 1, 3));
  expect_error(read_rigid_outputs(dir / "rows.mat", s), dir / "rows.mat",
               "rigid_outputs is " + std::to_string(s.outputs() - 1) + " x 3 but the model has " +
                   std::to_string(s.outputs()) + " outputs");
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(s.outputs(), 2);
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  write_mat(dir / "nan.mat", nan);
  expect_error(read_rigid_outputs(dir / "nan.mat", s), dir / "nan.mat",
               "rigid_outputs(3,2) is nan");
  write_mat(dir / "zero.mat", Eigen::MatrixXd::Zero(s.outputs(), 2));
  expect_error(read_rigid_outputs(dir / "zero.mat", s), dir / "zero.mat",
               "rigid_outputs has no non-zero direction");

  const StateSpace one = one_state();
  const auto check = [&](const char* name, const std::string& extra, const std::string& why) {
    write_one_state_json(dir / name, extra);
    expect_error(read_rigid_outputs(dir / name, one), dir / name, why);
  };
  check("entry.json", R"("rigid_outputs": [["x"]])", "field \"rigid_outputs\"");
  check("empty.json", R"("rigid_outputs": [])", "rigid_outputs is 0 x 0");
  EXPECT_FALSE(write_model(one, dir / "w.json", {}, Eigen::MatrixXd::Ones(2, 1)).ok())
      << "rigid outputs over other outputs must not be written";
}

}  // namespace
}  // namespace midaas::lti
