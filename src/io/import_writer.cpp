#include "io/import_writer.hpp"

#include <cstdio>
#include <sstream>

namespace afm::io {

namespace {

std::string cell(const std::vector<double>& col, std::size_t i) {
  if (col.empty()) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", col[i]);
  return buf;
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

} // namespace

std::string force_distance_csv(const ForceCurve& c) {
  std::ostringstream os;
  os << "segment,time_s,height_piezo_m,height_measured_m,deflection_m,force_N,tip_position_m\n";
  for (std::size_t i = 0; i < c.points(); ++i)
    os << c.segment[i] << ',' << cell(c.time, i) << ',' << cell(c.height_piezo, i) << ','
       << cell(c.height_measured, i) << ',' << cell(c.deflection, i) << ',' << cell(c.force, i) << ','
       << cell(c.tip_position, i) << '\n';
  return os.str();
}

nlohmann::json import_json(const ForceCurve& c) {
  nlohmann::json j;
  j["format"] = c.format;
  j["source"] = c.source;
  j["spring_constant_N_per_m"] = optional_number(c.spring_constant);
  j["sensitivity_m_per_V"] = optional_number(c.sensitivity);
  j["points"] = c.points();
  j["segments"] = nlohmann::json::array();
  for (const auto& s : c.segments) j["segments"].push_back({{"index", s.index}, {"name", s.name}, {"points", s.points}});
  nlohmann::json cols = nlohmann::json::array();
  const std::pair<const char*, const std::vector<double>*> all[] = {
      {"time_s", &c.time}, {"height_piezo_m", &c.height_piezo}, {"height_measured_m", &c.height_measured},
      {"deflection_m", &c.deflection}, {"force_N", &c.force}, {"tip_position_m", &c.tip_position}};
  for (const auto& [name, col] : all)
    if (!col->empty()) cols.push_back(name);
  j["columns"] = cols;
  j["header"] = c.header;
  return j;
}

std::string deformation_csv(const std::vector<double>& delta_c, const std::vector<double>& force) {
  std::ostringstream os;
  os << "delta_c_m,force_N\n";
  char buf[64];
  for (std::size_t i = 0; i < delta_c.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.10g,%.10g\n", delta_c[i], force[i]);
    os << buf;
  }
  return os.str();
}

} // namespace afm::io
