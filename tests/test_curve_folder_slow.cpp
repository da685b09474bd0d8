// `afmshell estimate DIR/` and `afmshell fit DIR/` (issue 11 item 6, app/curve_batch.hpp): one
// table for a folder of curves. Three Definity curves (kb = 5, 5.8, 7 x 1e-16 N m; odeint, 20
// points to 150 nm) made by `afmshell curve`, beside a file that is not DATA and one that cannot
// be read. The table must not depend on the threads nor on the order the files come in; a curve
// that fails is a row with its reason; a row holds what the single-curve command gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "problems/cli.hpp"

namespace {

namespace fs = std::filesystem;
using afm::testcases::run_afmshell;
using afm::testcases::scratch_dir;
using afm::testcases::slurp;

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) ADD_FAILURE() << "definity_fig7.toml has no '" << from << "'";
  else s.replace(at, from.size(), to);
  return s;
}

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, sep);) cells.push_back(c);
  return cells;
}

/// curve.csv's delta_c_m and force_N, from row `first` on (0: all), as a two-column DATA file.
void write_two_columns(const std::string& curve_csv, const std::string& path, std::size_t first = 0) {
  std::ifstream in(curve_csv);
  std::string line;
  std::getline(in, line);
  const auto head = split(line);
  const auto col = [&](const std::string& n) { return std::find(head.begin(), head.end(), n) - head.begin(); };
  const auto d = col("delta_c_m"), f = col("force_N");
  std::ofstream out(path);
  out << "delta_c_m,force_N\n";
  for (std::size_t row = 0; std::getline(in, line); ++row)
    if (row >= first) out << split(line)[d] << "," << split(line)[f] << "\n";
}

/// The table's lines, with the rows keyed by file.
std::map<std::string, std::vector<std::string>> rows_of(const std::string& csv, std::vector<std::string>& header) {
  std::stringstream ss(csv);
  std::string line;
  std::getline(ss, line);
  header = split(line);
  std::map<std::string, std::vector<std::string>> rows;
  while (std::getline(ss, line)) {
    std::vector<std::string> cells(1); // RFC 4180: a quoted cell may hold commas and "" for a quote
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char ch = line[i];
      if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
      else if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) cells.emplace_back();
      else cells.back() += ch;
    }
    rows[cells[0]] = cells;
  }
  return rows;
}

std::string cell(const std::vector<std::string>& header, const std::vector<std::string>& row, const std::string& name) {
  const auto i = std::find(header.begin(), header.end(), name) - header.begin();
  return static_cast<std::size_t>(i) < row.size() ? row[i] : "(no column " + name + ")";
}

std::string g10(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string without(std::string s, const std::string& prefix) {
  for (std::size_t at; (at = s.find(prefix)) != std::string::npos;) s.erase(at, prefix.size());
  return s;
}

class CurveFolder : public ::testing::Test {
 protected:
  static std::string dir, fit_case;

  static void SetUpTestSuite() {
    dir = scratch_dir("curve_folder");
    const std::string base = slurp(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml");
    fs::create_directories(dir + "/est");
    fs::create_directories(dir + "/fit");
    const std::pair<const char*, const char*> curves[] = {{"a", "5e-16"}, {"b", "5.8e-16"}, {"c", "7e-16"}};
    for (const auto& [name, kb] : curves) {
      std::string c = replaced(base, "bending_modulus = \"5.8e-16 N*m\"", std::string("bending_modulus = \"") + kb + " N*m\"");
      c = replaced(c, "max_deformation = \"400 nm\"", "max_deformation = \"150 nm\"");
      c = replaced(c, "points = 100", "points = 20\nintegrator = \"odeint\"");
      c = replaced(c, "snapshots = [\"77 nm\", \"200 nm\", \"400 nm\"]", "");
      const std::string cs = dir + "/case_" + name + ".toml";
      std::ofstream(cs) << c;
      std::string log;
      ASSERT_EQ(run_afmshell("curve " + cs + " --out " + dir + "/curve_" + name + " --no-plot -q", dir, log), 0) << log;
      write_two_columns(dir + "/curve_" + name + "/curve.csv", dir + "/est/curve_" + name + ".csv");
      if (name[0] != 'b') write_two_columns(dir + "/curve_" + name + "/curve.csv", dir + "/fit/curve_" + name + ".csv");
    }
    fit_case = dir + "/case_b.toml";
    for (const char* f : {"/est/README.md", "/fit/README.md"}) std::ofstream(dir + f) << "curves of the folder test\n";
    std::ofstream(dir + "/est/bad.csv") << "delta_c_nm,force_nN\n1,2\nabc,3\n";
    write_two_columns(dir + "/curve_a/curve.csv", dir + "/fit/far.csv", 14); // rows beyond 100 nm only
  }
};
std::string CurveFolder::dir, CurveFolder::fit_case;

TEST_F(CurveFolder, EstimateTableIsTheSameForAnyThreadsAndOrder) {
  std::string log;
  const std::string est = dir + "/est", args = " --case " + fit_case + " -q";
  EXPECT_EQ(run_afmshell("estimate " + est + args + " -j 1 --out " + dir + "/e1", dir, log), 3) << log; // bad.csv
  EXPECT_NE(log.find("1 of 4 curves not ok"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + est + "/" + args + " --threads 2 --out " + dir + "/e2", dir, log), 3) << log;
  EXPECT_EQ(run_afmshell("estimate " + est + "/curve_c.csv " + est + "/bad.csv " + est + "/curve_b.csv " + est +
                             "/README.md " + est + "/curve_a.csv" + args + " -j 2 --out " + dir + "/e3",
                         dir, log),
            3)
      << log;
  const std::string t1 = slurp(dir + "/e1/estimates.csv");
  EXPECT_EQ(t1, slurp(dir + "/e2/estimates.csv"));
  // files given one by one: `file` is the path as given (and the readers' messages name it so)
  EXPECT_EQ(without(t1, est + "/"), without(slurp(dir + "/e3/estimates.csv"), est + "/"));

  std::vector<std::string> h;
  auto rows = rows_of(t1, h);
  ASSERT_EQ(rows.size(), 5u) << t1;
  EXPECT_EQ(h[0], "file");
  EXPECT_EQ(cell(h, rows["README.md"], "status"), "skipped");
  EXPECT_EQ(cell(h, rows["bad.csv"], "status"), "unreadable");
  EXPECT_NE(t1.find("non-numeric cell 'abc'"), std::string::npos) << t1;
  for (const char* c : {"curve_a.csv", "curve_b.csv", "curve_c.csv"}) {
    EXPECT_EQ(cell(h, rows[c], "status"), "ok") << c;
    EXPECT_EQ(cell(h, rows[c], "route"), "reissner+cubic") << c;
  }
  // A row is what `afmshell estimate FILE` writes to estimate.json.
  ASSERT_EQ(run_afmshell("estimate " + est + "/curve_b.csv" + args + " --out " + dir + "/eb", dir, log), 0) << log;
  const auto one = nlohmann::json::parse(slurp(dir + "/eb/estimate.json"));
  for (const char* k : {"area_dilatation_modulus", "bending_modulus"}) {
    EXPECT_EQ(cell(h, rows["curve_b.csv"], k), g10(one[k]["value"].get<double>())) << k;
    EXPECT_EQ(cell(h, rows["curve_b.csv"], std::string(k) + "_stderr"), g10(one[k]["stderr"].get<double>())) << k;
  }
  for (const char* k : {"r2", "rms_N", "noise_N", "aic", "bic"})
    EXPECT_EQ(cell(h, rows["curve_b.csv"], k), g10(one[k].get<double>())) << k;
  const auto all = nlohmann::json::parse(slurp(dir + "/e1/estimates.json"));
  ASSERT_EQ(all["curves"].size(), 5u);
  EXPECT_EQ(all["counts"]["ok"], 3);
  EXPECT_EQ(all["curves"][2]["file"], "curve_a.csv");
  EXPECT_EQ(all["curves"][2]["correlation"]["names"].size(), 2u);
  // only curves that are read count for the exit code; a file that is not DATA does not
  EXPECT_EQ(run_afmshell("estimate " + est + "/curve_a.csv " + est + "/README.md" + args + " --out " + dir + "/e4", dir, log),
            0)
      << log;
}

TEST_F(CurveFolder, EstimateFolderBadInputIsExitCode2) {
  std::string log;
  const std::string args = " --case " + fit_case + " -q";
  fs::create_directories(dir + "/empty");
  EXPECT_EQ(run_afmshell("estimate " + dir + "/empty" + args + " --out " + dir + "/x", dir, log), 2);
  EXPECT_NE(log.find("holds no file"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + dir + "/est" + args + " -j -1 --out " + dir + "/x", dir, log), 2);
  EXPECT_NE(log.find("--threads -1"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + dir + "/est" + args + " --out " + dir + "/est", dir, log), 2);
  EXPECT_NE(log.find("is the DATA folder"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + dir + "/est " + dir + "/fit" + args + " --out " + dir + "/x", dir, log), 2);
  EXPECT_NE(log.find("a folder among several"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + dir + "/est/curve_a.csv " + dir + "/est/curve_a.csv" + args + " --out " + dir + "/x",
                         dir, log),
            2);
  EXPECT_NE(log.find("given twice"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("estimate " + dir + "/est" + args + " --route hertz --out " + dir + "/x", dir, log), 2);
  EXPECT_NE(log.find("allowed: auto, reissner"), std::string::npos) << log;
  EXPECT_EQ(run_afmshell("fit " + dir + "/fit" + args + " --free chi --out " + dir + "/x", dir, log), 2);
  EXPECT_NE(log.find("allowed: radius"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir + "/x"));
}

TEST_F(CurveFolder, FitTableIsTheSameForAnyThreadsAndOrder) {
  std::string log;
  const std::string fit = dir + "/fit";
  // 10-point curves of the Reissner part, no profile: 8 curves a fit.
  const std::string args = " --case " + fit_case +
                           " --free bending_modulus --fix-contact --points 10 --range :60nm --profile-points 0 -q";
  // The folder on 2 threads, and the files one by one in another order on 1 thread: the same table.
  EXPECT_EQ(run_afmshell("fit " + fit + args + " -j 2 --out " + dir + "/f2", dir, log), 3) << log; // far.csv fails
  EXPECT_EQ(run_afmshell("fit " + fit + "/far.csv " + fit + "/curve_c.csv " + fit + "/README.md " + fit + "/curve_a.csv" +
                             args + " -j 1 --out " + dir + "/f1",
                         dir, log),
            3)
      << log;
  const std::string t2 = slurp(dir + "/f2/fits.csv");
  EXPECT_EQ(without(t2, fit + "/"), without(slurp(dir + "/f1/fits.csv"), fit + "/"));

  std::vector<std::string> h;
  auto rows = rows_of(t2, h);
  ASSERT_EQ(rows.size(), 4u) << t2;
  EXPECT_EQ(cell(h, rows["README.md"], "status"), "skipped");
  EXPECT_EQ(cell(h, rows["far.csv"], "status"), "failed");
  EXPECT_NE(t2.find("no row of"), std::string::npos) << t2; // the --range holds none of far.csv's rows
  EXPECT_EQ(t2.find("non-finite"), std::string::npos) << t2;
  // each curve from its own estimate: the same model traced the data, so kb comes back
  const std::pair<const char*, double> truth[] = {{"curve_a.csv", 5e-16}, {"curve_c.csv", 7e-16}};
  for (const auto& [f, kb] : truth) {
    EXPECT_EQ(cell(h, rows[f], "status"), "converged") << f << "\n" << t2;
    EXPECT_NEAR(std::stod(cell(h, rows[f], "bending_modulus")) / kb, 1.0, 1e-4) << f;
    EXPECT_GT(std::stod(cell(h, rows[f], "bending_modulus_stderr")), 0.0) << f;
    EXPECT_GT(std::stod(cell(h, rows[f], "r2")), 0.9999) << f;
    EXPECT_EQ(cell(h, rows[f], "route"), "reissner+cubic") << f;
    for (const char* k : {"rms_N", "noise_N", "aic", "bic", "points", "iterations"}) EXPECT_NE(cell(h, rows[f], k), "") << k;
  }
  const auto all = nlohmann::json::parse(slurp(dir + "/f2/fits.json"));
  EXPECT_EQ(all["threads"], 2);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir + "/f1/fits.json"))["threads"], 1);
  EXPECT_EQ(all["counts"]["converged"], 2);
  ASSERT_EQ(all["curves"].size(), 4u);
  const auto& a = all["curves"][1]; // README.md, curve_a.csv, curve_c.csv, far.csv
  ASSERT_EQ(a["file"], "curve_a.csv");
  for (const char* k : {"free", "range_m", "r2", "aic", "bic", "rms_N", "noise_N", "correlation", "status", "reason", "start"})
    EXPECT_TRUE(a.contains(k)) << k;
  EXPECT_EQ(a["start"]["source"], "estimate"); // never an earlier curve's result
}

} // namespace
