#pragma once
// A synthetic AFM force curve with known calibration, baseline tilt and contact point, and
// writers of it in each instrument's own layout (tests only; docs/data-import.md).
//
// The shell answers F = K D sqrt(1 + D/D0) to its deformation D; the cantilever (spring k)
// travels u past contact, so D = u - F/k. The measured force adds a baseline a + b h before
// contact (a + b h_c after: subtracted only up to contact) and Gaussian noise.
#include <zip.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace afm::testdata {

struct Truth {
  double k = 0.05;                 ///< N/m
  double sensitivity = 4e-8;       ///< m/V
  double offset = 0.3e-9;          ///< a [N]
  double tilt = -1.5e-3;           ///< b [N/m]: F_b = a + b h
  double contact_height = 1.6e-6;  ///< h_c [m]
  double h_start = 2.0e-6, h_end = 1.0e-6;
  double K = 0.02, D0 = 200e-9;    ///< shell law
  double noise = 20e-12;           ///< N
  double dt = 1e-3;                ///< s per point
  std::size_t approach = 600, retract = 400;
  unsigned seed = 7;
};

struct Curve {
  std::vector<int> segment;
  std::vector<double> time, height, force, force_true, delta_true;
};

inline double shell_force(const Truth& t, double travel) {
  if (travel <= 0) return 0;
  double lo = 0, hi = travel;
  for (int i = 0; i < 200; ++i) {
    const double D = 0.5 * (lo + hi);
    const double F = t.K * D * std::sqrt(1 + D / t.D0);
    (D + F / t.k > travel ? hi : lo) = D;
  }
  const double D = 0.5 * (lo + hi);
  return t.K * D * std::sqrt(1 + D / t.D0);
}

inline Curve make_curve(const Truth& t) {
  Curve c;
  std::mt19937 rng(t.seed);
  std::normal_distribution<double> noise(0.0, t.noise);
  auto add = [&](int seg, double h) {
    const double travel = t.contact_height - h;
    const double F = shell_force(t, travel);
    const double base = t.offset + t.tilt * std::max(h, t.contact_height);
    c.segment.push_back(seg);
    c.time.push_back(t.dt * static_cast<double>(c.time.size()));
    c.height.push_back(h);
    c.force_true.push_back(F);
    c.delta_true.push_back(travel - F / t.k);
    c.force.push_back(F + base + noise(rng));
  };
  for (std::size_t i = 0; i < t.approach; ++i)
    add(0, t.h_start + (t.h_end - t.h_start) * static_cast<double>(i) / static_cast<double>(t.approach - 1));
  for (std::size_t i = 0; i < t.retract; ++i)
    add(1, t.h_end + (t.h_start - t.h_end) * static_cast<double>(i) / static_cast<double>(t.retract - 1));
  return c;
}

inline std::string g(double v, int digits = 10) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

inline void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

/// afmformats .tab, CRLF line ends as afmformats writes them; height (measured) = piezo + 5 um.
inline std::string tab_text(const Truth& t, const Curve& c) {
  std::ostringstream o;
  o << "# afmformats 0.18.0\r\n#\r\n# BEGIN METADATA\r\n# {\r\n#   \"duration\": " << g(t.dt * c.time.size())
    << ",\r\n#   \"enum\": 0,\r\n#   \"imaging mode\": \"force-distance\",\r\n#   \"instrument\": \"synthetic\",\r\n"
    << "#   \"point count\": " << c.time.size() << ",\r\n#   \"sensitivity\": " << g(t.sensitivity, 17)
    << ",\r\n#   \"spring constant\": " << g(t.k, 17) << "\r\n# }\r\n# END METADATA\r\n#\r\n"
    << "# force\theight (measured)\theight (piezo)\tindex\tsegment\ttime\r\n";
  for (std::size_t i = 0; i < c.time.size(); ++i)
    o << g(c.force[i], 8) << '\t' << g(c.height[i] + 5e-6, 8) << '\t' << g(c.height[i], 8) << '\t' << i << '\t'
      << (c.segment[i] ? "True" : "False") << '\t' << g(c.time[i], 8) << "\r\n";
  return o.str();
}

/// JPK text export: two segments, vDeflection in N.
inline std::string jpk_txt_text(const Truth& t, const Curve& c) {
  std::ostringstream o;
  o << "# TEXT EXPORT\n# data-description.instrument: synthetic\n# force-settings.type: relative-force-settings\n"
    << "# force-settings.relative-setpoint: 1.0E-8\n# date: Wed Dec 16 12:00:00 UTC 2026\n#\n";
  for (int s = 0; s < 2; ++s) {
    o << "# segmentIndex: " << s << "\n# segment: " << (s ? "retract" : "extend") << "\n"
      << "# columns: height vDeflection measuredHeight seriesTime time\n"
      << "# fancyNames: \"Height\" \"Vertical Deflection\" \"Height (measured)\" \"Series Time\" \"Segment Time\"\n"
      << "# sensitivity: " << g(t.sensitivity, 17) << "\n# springConstant: " << g(t.k, 17) << "\n"
      << "# calibrationSlots: calibrated force nominal elapsed elapsed\n# units: m N m s s\n#\n";
    for (std::size_t i = 0; i < c.time.size(); ++i)
      if (c.segment[i] == s)
        o << g(c.height[i], 9) << ' ' << g(c.force[i], 9) << ' ' << g(c.height[i] + 5e-6, 9) << ' ' << g(c.time[i]) << ' '
          << g(c.time[i]) << "\n";
    o << "\n";
  }
  return o.str();
}

/// AFM Workshop CSV: Z-sense = -height [nm]; force in nN, or T-B in volts (calibration "not set").
inline std::string workshop_text(const Truth& t, const Curve& c, bool volts) {
  std::ostringstream o;
  o << "Force-Distance Curve\nSoftware Version:\t4.0.0.62\n\nDate:\t16 December 2026\nTime:\t12:00:00\nMode:\tSingle\n"
    << "Point:\t1\nX, um:\t25.000000\nY, um:\t25.000000\n"
    << "Light Lever Gain, mV/nm:\t" << (volts ? "1.000000" : g(1e-6 / t.sensitivity)) << "\n"
    << "Force Constant, nN/nm:\t" << (volts ? "1.000000" : g(t.k)) << "\nZ Rate, nm/s:\t500.000000\n\n";
  const char* q = volts ? "T-B(V)" : "Force(nN)";
  o << "Extend Z-Sense(nm),Extend " << q << ",Retract Z-Sense(nm),Retract " << q << "\n";
  std::vector<std::size_t> a, r;
  for (std::size_t i = 0; i < c.time.size(); ++i) (c.segment[i] ? r : a).push_back(i);
  auto val = [&](std::size_t i) { return volts ? g(c.force[i] / (t.k * t.sensitivity), 8) : g(c.force[i] * 1e9, 8); };
  for (std::size_t j = 0; j < a.size(); ++j) {
    o << g(-c.height[a[j]] * 1e9, 9) << ',' << val(a[j]) << ',';
    if (j < r.size()) o << g(-c.height[r[j]] * 1e9, 9) << ',' << val(r[j]);
    else o << ',';
    o << "\n";
  }
  return o.str();
}

/// NT-MDT Nova: height [nm], approach DFL [nA], retract DFL [nA] with decimal commas, the
/// contact end first; `sens_m_per_A` converts DFL to deflection.
inline std::string ntmdt_text(const Truth& t, const Curve& c, double sens_m_per_A) {
  std::vector<std::size_t> a;
  for (std::size_t i = 0; i < c.time.size(); ++i)
    if (c.segment[i] == 0) a.push_back(i);
  auto comma = [](std::string s) {
    for (char& ch : s)
      if (ch == '.') ch = ',';
    return s;
  };
  std::ostringstream o;
  for (std::size_t j = a.size(); j-- > 0;) {
    const std::size_t i = a[j];
    const double dfl = c.force[i] / t.k / sens_m_per_A * 1e9;
    const double dfl_r = (c.force[i] + 0.5 * t.noise) / t.k / sens_m_per_A * 1e9;
    o << comma(g(c.height[i] * 1e9, 9)) << '\t' << comma(g(dfl, 8)) << '\t' << comma(g(dfl_r, 8)) << "\n";
  }
  return o.str();
}

/// Plain CSV with units in the header: Height (um), Force (nN), time_s.
inline std::string plain_text(const Curve& c) {
  std::ostringstream o;
  o << "# instrument: synthetic\nsegment,Height (um),Force (nN),time_s\n";
  for (std::size_t i = 0; i < c.time.size(); ++i)
    o << c.segment[i] << ',' << g(c.height[i] * 1e6, 10) << ',' << g(c.force[i] * 1e9, 10) << ',' << g(c.time[i]) << "\n";
  return o.str();
}

struct ZipEntry {
  std::string name, data;
};

inline void write_zip(const std::filesystem::path& p, const std::vector<ZipEntry>& entries) {
  std::filesystem::remove(p);
  int err = 0;
  zip_t* z = zip_open(p.string().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  for (const auto& e : entries) {
    if (e.name.back() == '/') {
      zip_dir_add(z, e.name.substr(0, e.name.size() - 1).c_str(), ZIP_FL_ENC_UTF_8);
      continue;
    }
    zip_source_t* s = zip_source_buffer(z, e.data.data(), e.data.size(), 0);
    zip_file_add(z, e.name.c_str(), s, ZIP_FL_OVERWRITE);
  }
  zip_close(z);
}

template <class T> std::string big_endian(const std::vector<T>& v) {
  std::string out;
  for (T x : v) {
    const auto u = static_cast<std::make_unsigned_t<T>>(x);
    for (int b = sizeof(T) - 1; b >= 0; --b) out += static_cast<char>((u >> (8 * b)) & 0xff);
  }
  return out;
}

/// A .jpk-force: vDeflection as signedshort volts through the shared-data lcd-info keys (newer
/// files), height as signedinteger through direct keys (older files), volts -> nominal ->
/// calibrated. With `calibrated = false` the distance and force slots are left undefined.
inline std::vector<ZipEntry> jpk_entries(const Truth& t, const Curve& c, bool calibrated = true) {
  const double vmult = 10.0 / 32768, voff = -0.25;
  const double hmult = 1e-9, hnominal = 2.5e-5, hcal = 0.9;
  std::vector<ZipEntry> e;
  e.push_back({"header.properties",
               "#Wed Dec 16 12:00:00 UTC 2026\njpk-data-file=spm-forcefile\nfile-format-version=2.0\n"
               "force-scan-series.description.instrument=synthetic\nforce-scan-series.header.position.x=1.0E-6\n"});
  std::ostringstream sh;
  sh << "lcd-infos.count=1\nlcd-info.0.type=raw-data\nlcd-info.0.channel.name=vDeflection\n"
     << "lcd-info.0.encoder.type=signedshort\nlcd-info.0.encoder.scaling.type=linear\n"
     << "lcd-info.0.encoder.scaling.style=offsetmultiplier\nlcd-info.0.encoder.scaling.offset=" << g(voff, 17) << "\n"
     << "lcd-info.0.encoder.scaling.multiplier=" << g(vmult, 17) << "\nlcd-info.0.encoder.scaling.unit.type=metric-unit\n"
     << "lcd-info.0.encoder.scaling.unit.unit=V\nlcd-info.0.conversion-set.conversions.list=distance force\n"
     << "lcd-info.0.conversion-set.conversions.default=force\nlcd-info.0.conversion-set.conversions.base=volts\n"
     << "lcd-info.0.conversion-set.conversion.volts.name=Volts\nlcd-info.0.conversion-set.conversion.volts.defined=false\n"
     << "lcd-info.0.conversion-set.conversion.distance.name=Distance\n"
     << "lcd-info.0.conversion-set.conversion.distance.defined=" << (calibrated ? "true" : "false") << "\n"
     << "lcd-info.0.conversion-set.conversion.distance.base-calibration-slot=volts\n";
  if (calibrated)
    sh << "lcd-info.0.conversion-set.conversion.distance.scaling.offset=0.0\n"
       << "lcd-info.0.conversion-set.conversion.distance.scaling.multiplier=" << g(t.sensitivity, 17) << "\n"
       << "lcd-info.0.conversion-set.conversion.distance.scaling.unit.unit=m\n";
  sh << "lcd-info.0.conversion-set.conversion.force.name=Force\n"
     << "lcd-info.0.conversion-set.conversion.force.defined=" << (calibrated ? "true" : "false") << "\n"
     << "lcd-info.0.conversion-set.conversion.force.base-calibration-slot=distance\n";
  if (calibrated)
    sh << "lcd-info.0.conversion-set.conversion.force.scaling.offset=0.0\n"
       << "lcd-info.0.conversion-set.conversion.force.scaling.multiplier=" << g(t.k, 17) << "\n"
       << "lcd-info.0.conversion-set.conversion.force.scaling.unit.unit=N\n";
  e.push_back({"shared-data/header.properties", sh.str()});
  for (int s = 0; s < 2; ++s) {
    std::vector<std::int16_t> dv;
    std::vector<std::int32_t> hv;
    for (std::size_t i = 0; i < c.time.size(); ++i) {
      if (c.segment[i] != s) continue;
      const double volts = c.force[i] / (t.k * t.sensitivity);
      dv.push_back(static_cast<std::int16_t>(std::lround((volts - voff) / vmult)));
      const double hv_volts = c.height[i] / hcal / hnominal;
      hv.push_back(static_cast<std::int32_t>(std::lround(hv_volts / hmult)));
    }
    const std::string dir = "segments/" + std::to_string(s) + "/";
    std::ostringstream p;
    p << "force-segment-header.num-points=" << dv.size() << "\nforce-segment-header.duration="
      << g(t.dt * dv.size()) << "\nforce-segment-header.settings.style=" << (s ? "retract" : "extend") << "\n"
      << "force-segment-header.time-stamp=2026-12-16 12\\:00\\:00.000 UTC+0000\n"
      << "channels.list=vDeflection height\nchannel.vDeflection.lcd-info.*=0\n"
      << "channel.vDeflection.data.file.name=channels/vDeflection.dat\nchannel.vDeflection.data.file.format=raw\n"
      << "channel.vDeflection.data.type=short\n"
      << "channel.height.data.file.name=channels/height.dat\nchannel.height.data.file.format=raw\n"
      << "channel.height.data.type=integer\nchannel.height.data.encoder.type=signedinteger\n"
      << "channel.height.data.encoder.scaling.offset=0.0\nchannel.height.data.encoder.scaling.multiplier=" << g(hmult, 17) << "\n"
      << "channel.height.data.encoder.scaling.unit.unit=V\nchannel.height.conversion-set.conversions.list=nominal calibrated\n"
      << "channel.height.conversion-set.conversions.base=volts\n"
      << "channel.height.conversion-set.conversion.nominal.defined=true\n"
      << "channel.height.conversion-set.conversion.nominal.base-calibration-slot=volts\n"
      << "channel.height.conversion-set.conversion.nominal.scaling.offset=0.0\n"
      << "channel.height.conversion-set.conversion.nominal.scaling.multiplier=" << g(hnominal, 17) << "\n"
      << "channel.height.conversion-set.conversion.nominal.scaling.unit.unit=m\n"
      << "channel.height.conversion-set.conversion.calibrated.defined=true\n"
      << "channel.height.conversion-set.conversion.calibrated.base-calibration-slot=nominal\n"
      << "channel.height.conversion-set.conversion.calibrated.scaling.offset=0.0\n"
      << "channel.height.conversion-set.conversion.calibrated.scaling.multiplier=" << g(hcal, 17) << "\n"
      << "channel.height.conversion-set.conversion.calibrated.scaling.unit.unit=m\n";
    e.push_back({dir, ""});
    e.push_back({dir + "segment-header.properties", p.str()});
    e.push_back({dir + "channels/vDeflection.dat", big_endian(dv)});
    e.push_back({dir + "channels/height.dat", big_endian(hv)});
  }
  return e;
}

} // namespace afm::testdata
