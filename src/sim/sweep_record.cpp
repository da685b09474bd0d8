// The per-point record of a sweep: identities, DIR/points/NNNN/metadata.json written and read.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/sweep.hpp"
#include "sim/sweep_record.hpp"

#include "io/results_writer.hpp"

namespace afm::sim {
namespace fs = std::filesystem;
namespace {

std::string fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

nlohmann::json record_opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
std::optional<double> record_opt(const nlohmann::json& j) {
  return j.is_number() ? std::optional<double>(j.get<double>()) : std::nullopt;
}

/// The options that change a point's curve, appended only when set (earlier sweeps keep their
/// identities).
std::string curve_options(const SweepSpec& s) {
  return std::string(s.stop_at_buckling ? "--stop-at buckling\n" : "") + (s.warm_start ? "--warm-start\n" : "");
}

} // namespace

std::string sweep_identity(const SweepSpec& s) {
  std::string t = s.case_identity + "\n" + curve_options(s);
  for (const SweepAxis& a : s.grid.axes) {
    t += a.key + "=";
    for (double v : a.values) t += exact(v) + ",";
    t += "\n";
  }
  return fnv1a(t);
}

std::string point_identity(const SweepSpec& s, std::size_t index) {
  std::string t = s.case_identity + "\n" + curve_options(s);
  const auto v = s.grid.values(index);
  for (std::size_t k = 0; k < v.size(); ++k) t += s.grid.axes[k].key + "=" + exact(v[k]) + "\n";
  return fnv1a(t);
}

std::size_t shard_unit(const SweepSpec& s, std::size_t index) {
  return s.warm_start ? index / std::max<std::size_t>(1, s.grid.axes.back().values.size()) : index;
}

std::string point_dir(const SweepSpec& s, std::size_t index) {
  const int width = std::max<int>(4, static_cast<int>(std::to_string(s.grid.size() - 1).size()));
  char b[32];
  std::snprintf(b, sizeof b, "%0*zu", width, index);
  return (fs::path(s.dir) / "points" / b).string();
}

nlohmann::json record_json(const SweepSpec& s, const PointRecord& r) {
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t k = 0; k < r.values.size(); ++k) values[s.grid.axes[k].key] = r.values[k];
  nlohmann::json j{{"identity", point_identity(s, r.index)},
          {"index", r.index},
          {"values", values},
          {"status", r.status},
          {"reason", io::finite_text(r.reason)},
          {"seconds", r.seconds},
          {"buckling_delta_c_m", record_opt(r.buckling_delta_c_m)},
          {"buckling_force_N", record_opt(r.buckling_force_N)},
          {"delta_c_m", r.delta_c_m},
          {"force_N", r.force_N},
          {"approach_delta_c_m", r.approach_delta_c_m},
          {"approach_force_N", r.approach_force_N}};
  if (s.warm_start) j["warm_started"] = r.warm_started;
  return j;
}

void begin_point(const SweepSpec& s, std::size_t index) {
  const fs::path d = point_dir(s, index);
  fs::create_directories(d);
  fs::remove(d / "metadata.json"); // the done-marker goes first, so a crash leaves an unfinished point
  fs::remove(d / "curve.csv");
  fs::remove(d / "zero_force_state.json");
}

void write_zero_force_state(const SweepSpec& s, std::size_t index, const WarmStart& w) {
  const nlohmann::json j{{"state", std::vector<double>(w.state.data(), w.state.data() + w.state.size())},
                         {"solver_settings", w.solver_settings}};
  io::write_text_atomically((fs::path(point_dir(s, index)) / "zero_force_state.json").string(), j.dump() + "\n");
}

WarmStart read_zero_force_state(const SweepSpec& s, std::size_t index) {
  WarmStart w;
  std::ifstream f(fs::path(point_dir(s, index)) / "zero_force_state.json");
  if (!f) return w;
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    const auto v = j.at("state").get<std::vector<double>>();
    w.state = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
    w.solver_settings = j.at("solver_settings");
  } catch (const std::exception&) {
    w = WarmStart{}; // unreadable: the successor starts cold
  }
  return w;
}

void finish_point(const SweepSpec& s, const PointRecord& r, nlohmann::json metadata) {
  metadata["sweep_point"] = record_json(s, r);
  io::write_text_atomically((fs::path(point_dir(s, r.index)) / "metadata.json").string(), metadata.dump(1) + "\n");
}

std::optional<PointRecord> read_point(const SweepSpec& s, std::size_t index) {
  std::ifstream f(fs::path(point_dir(s, index)) / "metadata.json");
  if (!f) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(f).at("sweep_point");
    if (j.at("identity").get<std::string>() != point_identity(s, index)) return std::nullopt;
    PointRecord r;
    r.index = index;
    r.values = s.grid.values(index);
    r.status = j.at("status").get<std::string>();
    r.reason = j.at("reason").get<std::string>();
    r.seconds = j.at("seconds").get<double>();
    r.buckling_delta_c_m = record_opt(j.at("buckling_delta_c_m"));
    r.buckling_force_N = record_opt(j.at("buckling_force_N"));
    r.delta_c_m = j.at("delta_c_m").get<std::vector<double>>();
    r.force_N = j.at("force_N").get<std::vector<double>>();
    r.approach_delta_c_m = j.at("approach_delta_c_m").get<std::vector<double>>();
    r.approach_force_N = j.at("approach_force_N").get<std::vector<double>>();
    if (r.delta_c_m.size() != r.force_N.size() || r.approach_delta_c_m.size() != r.approach_force_N.size())
      return std::nullopt;
    r.warm_started = j.value("warm_started", false);
    r.resumed = true;
    return r;
  } catch (const std::exception&) {
    return std::nullopt; // unreadable: computed again
  }
}

} // namespace afm::sim
