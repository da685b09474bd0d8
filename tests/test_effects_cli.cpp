// `afmshell curve` with measurement effects (issue 12 step 1): curve.csv keeps the model's
// columns and adds delta_measured_m, force_measured_N, which are measure() of the model's
// Delta_C and F; without an effect the columns are absent; metadata.json records [effects].
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "model/measurement_effects.hpp"
#include "problems/cli.hpp"

using namespace afm;

namespace {

/// cases/definity_fig7.toml, cut to 60 nm and 6 points with odeint, plus `effects`.
std::string short_definity(const std::string& dir, const std::string& effects) {
  std::ifstream in(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("max_deformation", 0) == 0) line = "max_deformation = \"60 nm\"";
    else if (line.rfind("points", 0) == 0) line = "points = 6\nintegrator = \"odeint\"";
    else if (line.rfind("snapshots", 0) == 0) line = "snapshots = []";
    out << line << "\n";
  }
  if (!effects.empty()) out << "\n[effects]\n" << effects << "\n";
  const std::string path = dir + "/definity_short.toml";
  std::ofstream(path) << out.str();
  return path;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Table read_csv(const std::string& path) {
  Table t;
  std::istringstream in(testcases::slurp(path));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream h(line);
  while (std::getline(h, cell, ',')) t.header.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::vector<double> row;
    while (std::getline(r, cell, ',')) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

} // namespace

TEST(EffectsCli, CurveAddsTheMeasuredColumns) {
  const std::string dir = testcases::scratch_dir("effects_cli");
  const std::string effects =
      "cantilever_stiffness = \"0.05 N/m\"\ncontact_offset = \"-5 nm\"\nforce_offset = \"0.2 nN\"\n"
      "force_tilt = \"1 mN/m\"\nsensitivity_scale = 1.1";
  std::string out;
  ASSERT_EQ(testcases::run_afmshell("curve " + short_definity(dir, effects) + " -o " + dir + "/on -q --no-plot", dir, out),
            0)
      << out;
  const Table on = read_csv(dir + "/on/curve.csv");
  const int d = on.column("delta_c_m"), f = on.column("force_N");
  const int dm = on.column("delta_measured_m"), fm = on.column("force_measured_N");
  ASSERT_GE(d, 0);
  ASSERT_GE(dm, 0) << "no delta_measured_m column";
  ASSERT_GE(fm, 0) << "no force_measured_N column";
  EXPECT_EQ(on.header[0], "z_cs_m"); // the model's columns come first, as without effects
  model::MeasurementEffects e;
  e.cantilever_stiffness = 0.05;
  e.contact_offset = -5e-9;
  e.force_offset = 0.2e-9;
  e.force_tilt = 1e-3;
  e.sensitivity_scale = 1.1;
  ASSERT_GE(on.rows.size(), 5u);
  double fmax = 0;
  for (const auto& r : on.rows) fmax = std::max(fmax, std::abs(r[f]));
  EXPECT_GT(fmax, 1e-10);
  for (const auto& r : on.rows) {
    const model::MeasuredPoint p = model::measure(e, r[d], r[f]);
    EXPECT_NEAR(r[dm], p.delta, 1e-9 * std::abs(p.delta) + 1e-18);
    EXPECT_NEAR(r[fm], p.force, 1e-9 * std::abs(p.force) + 1e-20);
  }
  const auto meta = nlohmann::json::parse(testcases::slurp(dir + "/on/metadata.json"));
  EXPECT_DOUBLE_EQ(meta["case"]["effects"]["cantilever_stiffness_N_per_m"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(meta["case"]["effects"]["sensitivity_scale"].get<double>(), 1.1);

  ASSERT_EQ(testcases::run_afmshell("curve " + short_definity(dir, "") + " -o " + dir + "/off -q --no-plot", dir, out), 0)
      << out;
  const Table off = read_csv(dir + "/off/curve.csv");
  EXPECT_EQ(off.column("delta_measured_m"), -1);
  EXPECT_EQ(off.column("force_measured_N"), -1);
  ASSERT_EQ(off.rows.size(), on.rows.size());
  // measurement effects leave the model's curve alone
  for (size_t i = 0; i < off.rows.size(); ++i) EXPECT_EQ(off.rows[i][f], on.rows[i][f]) << i;
  const auto meta_off = nlohmann::json::parse(testcases::slurp(dir + "/off/metadata.json"));
  EXPECT_TRUE(meta_off["case"]["effects"]["cantilever_stiffness_N_per_m"].is_null());
}
