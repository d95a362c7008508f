// The exported model round-trips through lti::read_model, and `midaas model poles` on it prints a
// table the model document agrees with; `midaas sim` writes the run layout `identify` reads.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adapt/lti/mat_file.hpp"
#include "adapt/lti/model_file.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "tests/plant_sim/doc_table.hpp"

namespace midaas::plant {
namespace {

std::filesystem::path tmp(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("plant_cli_" + std::to_string(::getpid()) + "_" + name);
}

std::string run(const std::string& args, int* rc = nullptr) {
  const std::string cmd = std::string(MIDAAS_BINARY_DIR) + "/bin/midaas " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe))
    out += buf;
  const int status = pipe ? ::pclose(pipe) : -1;
  if (rc)
    *rc = status;
  return out;
}

TEST(PlantCli, ExportedModelReadsBackWithNamesAndModes) {
  const auto mat = tmp("fa18c.mat");
  int rc = 0;
  const std::string out =
      run("model export --aircraft fa18c --config full-stores --out " + mat.string(), &rc);
  ASSERT_EQ(rc, 0) << out;
  auto sys = lti::read_model(mat);
  ASSERT_TRUE(sys.ok()) << sys.error().message;
  const AircraftModel& m = reference_aircraft();
  EXPECT_EQ(sys->A, m.continuous.A);
  EXPECT_EQ(sys->D, m.continuous.D);
  EXPECT_EQ(sys->output_names, m.continuous.output_names);
  EXPECT_EQ(sys->input_names, m.continuous.input_names);
  auto reader = lti::MatFileReader::open(mat);
  ASSERT_TRUE(reader.ok());
  auto labels = reader->strings("mode_labels");
  ASSERT_TRUE(labels.ok());
  EXPECT_EQ(labels->size(), m.modes.size());
  EXPECT_EQ(labels->front(), m.modes.front().label);
  // The gusts travel as disturbance inputs beside the commanded ones, in both formats.
  auto gusts = lti::read_disturbances(mat, *sys);
  ASSERT_TRUE(gusts.ok()) << gusts.error().message;
  EXPECT_EQ(gusts->Bw, m.gust_input);
  EXPECT_EQ(gusts->Dw, m.gust_feedthrough);
  EXPECT_EQ(gusts->names, (std::vector<std::string>{"gust_u_m_s", "gust_v_m_s", "gust_w_m_s"}));
  // So do the rigid-body output directions of the sensor positions.
  auto rigid = lti::read_rigid_outputs(mat, *sys);
  ASSERT_TRUE(rigid.ok()) << rigid.error().message;
  EXPECT_EQ(*rigid, m.rigid_body_outputs());
  auto json_out =
      run("model export --aircraft fa18c --config clean --out " + tmp("clean.json").string(), &rc);
  ASSERT_EQ(rc, 0) << json_out;
  auto js = lti::read_model(tmp("clean.json"));
  ASSERT_TRUE(js.ok()) << js.error().message;
  EXPECT_EQ(js->states(), 106);
  auto js_gusts = lti::read_disturbances(tmp("clean.json"), *js);
  ASSERT_TRUE(js_gusts.ok()) << js_gusts.error().message;
  auto clean = reference_aircraft("clean", "");
  ASSERT_TRUE(clean.ok()) << clean.error().message;
  EXPECT_EQ(js_gusts->Bw, clean->gust_input);
  EXPECT_EQ(js_gusts->Dw, clean->gust_feedthrough);
  EXPECT_EQ(js_gusts->names, gusts->names);
  auto js_rigid = lti::read_rigid_outputs(tmp("clean.json"), *js);
  ASSERT_TRUE(js_rigid.ok()) << js_rigid.error().message;
  EXPECT_EQ(*js_rigid, clean->rigid_body_outputs());
  std::filesystem::remove(mat);
  std::filesystem::remove(tmp("clean.json"));
}

TEST(PlantCli, ModelPolesOnTheExportAgreesWithTheDocument) {
  const auto mat = tmp("poles.mat");
  int rc = 0;
  ASSERT_EQ(
      (run("model export --aircraft fa18c --config full-stores --out " + mat.string(), &rc), rc),
      0);
  const std::string table = run("model poles " + mat.string(), &rc);
  ASSERT_EQ(rc, 0) << table;
  // Rows: index, freq [Hz], zeta, |lambda|, class, pole.
  std::vector<std::pair<double, double>> rows;
  std::istringstream in(table);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    int index;
    double hz, zeta;
    if (ls >> index >> hz >> zeta)
      rows.emplace_back(hz, zeta);
  }
  const test::DocTable doc = test::read_doc_table("full-stores", "ref");
  ASSERT_FALSE(doc.modes.empty());
  for (const auto& d : doc.modes) {
    bool found = false;
    for (const auto& [hz, zeta] : rows) {
      found |= std::abs(hz - d.hz) < 0.001 && std::abs(zeta - d.damping) < 0.0002;
    }
    EXPECT_TRUE(found) << d.label << " " << d.hz << " Hz " << d.damping;
  }
  std::filesystem::remove(mat);
}

TEST(PlantCli, SimWritesTheRunLayout) {
  const auto out = tmp("run.mat");
  int rc = 0;
  const std::string log =
      run("sim --aircraft fa18c --config full-stores --scenario " + std::string(MIDAAS_SOURCE_DIR) +
              "/plant_sim/scenarios/identification.json --seconds 2 --out " + out.string(),
          &rc);
  ASSERT_EQ(rc, 0) << log;
  auto r = lti::MatFileReader::open(out);
  ASSERT_TRUE(r.ok());
  auto u = r->matrix("u"), y = r->matrix("y");
  ASSERT_TRUE(u.ok() && y.ok());
  EXPECT_EQ(u->rows(), 500);
  EXPECT_EQ(u->cols(), 4);
  EXPECT_EQ(y->cols(), 81);
  EXPECT_NEAR(*r->scalar("Ts"), 0.004, 1e-15);
  EXPECT_GT(u->col(0).cwiseAbs().maxCoeff(), 0.0);  // excitation reached the commands
  const auto csv = tmp("run.csv");
  ASSERT_EQ((run("sim --seconds 0.1 --out " + csv.string(), &rc), rc), 0);
  std::ifstream c(csv);
  std::string header;
  std::getline(c, header);
  EXPECT_EQ(header.rfind("time,stabilator_cmd,aileron_cmd,rudder_cmd,throttle_cmd,cg_p,", 0), 0u);
  int lines = 0;
  while (std::getline(c, header))
    ++lines;
  EXPECT_EQ(lines, 25);
  const std::string bad =
      run("sim --seconds 1 --scenario /nonexistent.json --out " + csv.string(), &rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(bad.find("/nonexistent.json: cannot open scenario file"), std::string::npos) << bad;
  std::filesystem::remove(out);
  std::filesystem::remove(csv);
}

}  // namespace
}  // namespace midaas::plant
