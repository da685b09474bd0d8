// JPK .jpk-force: a zip of header.properties, shared-data/header.properties (newer files:
// channel keys "lcd-info.*=N" point into it), segments/N/segment-header.properties and
// segments/N/channels/NAME.dat, big-endian raw channels. raw -> volts by
// data.encoder.scaling.{offset,multiplier}, then calibration slots, each naming its
// base-calibration-slot: vDeflection volts -> distance (multiplier = sensitivity) -> force
// (multiplier = spring constant); height volts -> nominal -> calibrated.
#include <zip.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>

#include "io/import_formats.hpp"
#include "io/import_text.hpp"

namespace afm::io::detail {

namespace {

using Props = std::map<std::string, std::string>;

struct Archive {
  std::string path;
  std::unique_ptr<zip_t, int (*)(zip_t*)> z{nullptr, zip_close};

  explicit Archive(const std::string& p) : path(p) {
    int err = 0;
    zip_t* a = zip_open(p.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &err);
    if (!a) {
      zip_error_t ze;
      zip_error_init_with_code(&ze, err);
      const std::string why = zip_error_strerror(&ze);
      zip_error_fini(&ze);
      fail(p, 0, 0, "not a readable zip archive, truncated or damaged (" + why + "); a .jpk-force file is a zip");
    }
    z.reset(a);
  }
  bool has(const std::string& name) const { return zip_name_locate(z.get(), name.c_str(), 0) >= 0; }
  std::string read(const std::string& name) const {
    zip_stat_t st;
    if (zip_stat(z.get(), name.c_str(), 0, &st) != 0) fail(path, 0, 0, "missing entry '" + name + "' in the archive");
    std::unique_ptr<zip_file_t, int (*)(zip_file_t*)> f(zip_fopen(z.get(), name.c_str(), 0), zip_fclose);
    if (!f) fail(path, 0, 0, "cannot open entry '" + name + "' (" + zip_strerror(z.get()) + ")");
    std::string s(st.size, '\0');
    const zip_int64_t n = zip_fread(f.get(), s.data(), st.size);
    if (n < 0 || static_cast<zip_uint64_t>(n) != st.size)
      fail(path, 0, 0, "entry '" + name + "' is truncated or damaged (" + zip_file_strerror(f.get()) + ")");
    return s;
  }
};

/// Java .properties: key=value or key: value, '#'/'!' comments, backslash escapes.
Props parse_properties(const std::string& text) {
  Props p;
  std::string logical;
  auto flush = [&](std::string line) {
    const std::string_view l = trim(line);
    if (l.empty() || l.front() == '#' || l.front() == '!') return;
    std::string key, val;
    bool in_key = true, esc = false;
    for (char ch : l) {
      if (esc) {
        (in_key ? key : val) += ch == 't' ? '\t' : ch == 'n' ? '\n' : ch;
        esc = false;
      } else if (ch == '\\') esc = true;
      else if (in_key && (ch == '=' || ch == ':')) in_key = false;
      else (in_key ? key : val) += ch;
    }
    p[std::string(trim(key))] = std::string(trim(val));
  };
  for (const auto& line : split(text, '\n')) {
    std::string l(line);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    std::size_t slashes = 0;
    for (auto it = l.rbegin(); it != l.rend() && *it == '\\'; ++it) ++slashes;
    if (slashes % 2 == 1) {
      logical += l.substr(0, l.size() - 1);
      continue;
    }
    flush(logical + l);
    logical.clear();
  }
  if (!logical.empty()) flush(logical);
  return p;
}

/// "channel.X.lcd-info.*=N" -> the shared "lcd-info.N.REST" keys as "channel.X.REST".
void substitute_shared(Props& p, const Props& shared) {
  Props add;
  for (const auto& [key, val] : p) {
    if (!key.ends_with(".*")) continue;
    const std::string head = key.substr(0, key.size() - 2);
    const auto dot = head.rfind('.');
    if (dot == std::string::npos) continue;
    const std::string prefix = head.substr(dot + 1) + "." + val + ".";
    for (const auto& [sk, sv] : shared)
      if (sk.starts_with(prefix)) add[head.substr(0, dot) + "." + sk.substr(prefix.size())] = sv;
  }
  p.insert(add.begin(), add.end());
}

struct Reader {
  const Archive& zip;
  Props props;
  std::string where;

  const std::string* get(const std::string& key) const {
    const auto it = props.find(key);
    return it == props.end() ? nullptr : &it->second;
  }
  std::string need(const std::string& key) const {
    if (const auto* v = get(key)) return *v;
    fail(zip.path, 0, 0, "missing key '" + key + "' in " + where);
  }
  double number(const std::string& key) const {
    const std::string v = need(key);
    const auto x = try_number(v);
    if (!x) fail(zip.path, 0, 0, "key '" + key + "' = '" + v + "' in " + where + " is not a number");
    return *x;
  }
  std::optional<double> maybe(const std::string& key) const {
    const auto* v = get(key);
    return v ? try_number(*v) : std::nullopt;
  }
};

template <class T> T from_big_endian(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (std::endian::native == std::endian::little) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    for (std::size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
  }
  return v;
}

/// The channel in its base slot (volts for vDeflection): encoder applied.
std::vector<double> read_raw(const Reader& r, const std::string& dir, const std::string& name, std::size_t n) {
  const std::string ch = "channel." + name + ".";
  const std::string* file = r.get(ch + "data.file.name");
  const std::string entry = dir + (file ? *file : "channels/" + name + ".dat");
  const std::string bytes = r.zip.read(entry);
  auto key = [&](const std::string& rest) {
    return r.get(ch + "data." + rest) ? ch + "data." + rest : ch + rest;
  };
  const std::string type = r.need(ch + "data.type");
  const std::string enc = r.get(key("encoder.type")) ? *r.get(key("encoder.type")) : type;
  std::size_t size = 0;
  if (enc == "signedshort" || enc == "unsignedshort" || enc == "short") size = 2;
  else if (enc == "signedinteger" || enc == "unsignedinteger" || enc == "integer" || enc == "float" || enc == "float-data") size = 4;
  else if (enc == "signedlong" || enc == "long" || enc == "double" || enc == "double-data") size = 8;
  else fail(r.zip.path, 0, 0, "channel " + name + " in " + entry + ": data type '" + enc +
                                    "'; allowed: signedshort, unsignedshort, signedinteger, unsignedinteger, signedlong, float, double");
  if (bytes.size() != n * size)
    fail(r.zip.path, 0, 0, "channel " + name + " in " + entry + " has " + std::to_string(bytes.size()) + " bytes; " +
                               std::to_string(n) + " points of " + std::to_string(size) + " bytes expected (truncated?)");
  const double mult = r.maybe(key("encoder.scaling.multiplier")).value_or(1.0);
  const double off = r.maybe(key("encoder.scaling.offset")).value_or(0.0);
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + i * size;
    double raw = 0;
    if (enc == "signedshort" || enc == "short") raw = from_big_endian<std::int16_t>(p);
    else if (enc == "unsignedshort") raw = from_big_endian<std::uint16_t>(p);
    else if (enc == "signedinteger" || enc == "integer") raw = from_big_endian<std::int32_t>(p);
    else if (enc == "unsignedinteger") raw = from_big_endian<std::uint32_t>(p);
    else if (enc == "signedlong" || enc == "long") raw = static_cast<double>(from_big_endian<std::int64_t>(p));
    else if (size == 4) raw = std::bit_cast<float>(from_big_endian<std::uint32_t>(p));
    else raw = std::bit_cast<double>(from_big_endian<std::uint64_t>(p));
    v[i] = raw * mult + off;
  }
  return v;
}

/// Base-slot values carried up to `slot` through the chain of calibration slots; the unit.
std::string to_slot(const Reader& r, const std::string& name, const std::string& slot, std::vector<double>& v) {
  const std::string cs = "channel." + name + ".conversion-set.";
  const std::string base = r.get(cs + "conversions.base") ? *r.get(cs + "conversions.base") : "volts";
  std::vector<std::pair<double, double>> steps;
  std::string cur = slot;
  for (int guard = 0; cur != base; ++guard) {
    if (guard > 8) fail(r.zip.path, 0, 0, "channel " + name + ": calibration slots form a loop in " + r.where);
    const std::string c = cs + "conversion." + cur + ".";
    steps.emplace_back(r.number(c + "scaling.multiplier"), r.maybe(c + "scaling.offset").value_or(0.0));
    cur = r.need(c + "base-calibration-slot");
  }
  for (auto it = steps.rbegin(); it != steps.rend(); ++it)
    for (double& x : v) x = x * it->first + it->second;
  if (slot == base) {
    for (const char* k : {".data.encoder.scaling.unit.unit", ".encoder.scaling.unit.unit"})
      if (const auto* u = r.get("channel." + name + k)) return *u;
    return "V";
  }
  const std::string u = cs + "conversion." + slot + ".scaling.unit";
  if (const auto* x = r.get(u + ".unit")) return *x;
  if (const auto* x = r.get(u)) return *x;
  return "";
}

bool slot_defined(const Reader& r, const std::string& name, const std::string& slot) {
  const std::string c = "channel." + name + ".conversion-set.conversion." + slot + ".";
  const auto* d = r.get(c + "defined");
  return r.get(c + "scaling.multiplier") && !(d && *d == "false");
}

} // namespace

ForceCurve read_jpk_force(const std::filesystem::path& path, const ImportOptions& o) {
  const Archive zip(path.string());
  if (!zip.has("header.properties")) fail(zip.path, 0, 0, "missing entry 'header.properties' in the archive (not a JPK force file)");
  const Props general = parse_properties(zip.read("header.properties"));
  const Props shared = zip.has("shared-data/header.properties") ? parse_properties(zip.read("shared-data/header.properties")) : Props{};
  ForceCurve c;
  for (const auto& [k, v] : general) c.header[k] = v;
  std::vector<std::string> names;
  double t0 = 0;
  std::optional<double> file_k, file_s;
  nlohmann::json segment_keys = nlohmann::json::object();
  for (int s = 0;; ++s) {
    const std::string dir = "segments/" + std::to_string(s) + "/";
    if (!zip.has(dir + "segment-header.properties")) break;
    Reader r{zip, parse_properties(zip.read(dir + "segment-header.properties")), dir + "segment-header.properties"};
    substitute_shared(r.props, shared);
    r.props.insert(general.begin(), general.end());
    for (const auto& [k, v] : r.props) segment_keys[std::to_string(s)][k] = v;
    const double np = r.number("force-segment-header.num-points");
    if (!(np >= 0 && np <= 1e9) || np != std::floor(np)) fail(zip.path, 0, 0, "force-segment-header.num-points is not a count in " + r.where);
    const auto n = static_cast<std::size_t>(np);
    const std::string* style = r.get("force-segment-header.settings.style");
    names.push_back(style ? *style : "segment " + std::to_string(s));
    if (n == 0) continue;
    if (!r.get("channel.vDeflection.data.type")) fail(zip.path, 0, 0, "missing channel vDeflection in " + r.where);
    std::vector<double> d = read_raw(r, dir, "vDeflection", n);
    const std::string base = r.get("channel.vDeflection.conversion-set.conversions.base") ? *r.get("channel.vDeflection.conversion-set.conversions.base") : "volts";
    if (slot_defined(r, "vDeflection", "distance")) file_s = r.number("channel.vDeflection.conversion-set.conversion.distance.scaling.multiplier");
    if (slot_defined(r, "vDeflection", "force")) file_k = r.number("channel.vDeflection.conversion-set.conversion.force.scaling.multiplier");
    const double sens = require_sensitivity(zip.path, o, file_s, "to convert vDeflection from volts (the file's distance slot is not calibrated)");
    const double k = require_spring_constant(zip.path, o, file_k, "to convert vDeflection to force (the file's force slot is not calibrated)");
    const double off_d = o.sensitivity || !file_s ? 0.0 : r.maybe("channel.vDeflection.conversion-set.conversion.distance.scaling.offset").value_or(0.0);
    const double off_f = o.spring_constant || !file_k ? 0.0 : r.maybe("channel.vDeflection.conversion-set.conversion.force.scaling.offset").value_or(0.0);
    const std::string base_unit = to_slot(r, "vDeflection", base, d);
    if (base_unit != "V") fail(zip.path, 0, 0, "vDeflection base slot in '" + base_unit + "' in " + r.where + "; allowed: V");
    for (double& x : d) {
      x = x * sens + off_d;
      c.deflection.push_back(x);
      c.force.push_back(x * k + off_f);
    }
    c.spring_constant = k;
    c.sensitivity = sens;
    auto height = [&](std::initializer_list<const char*> chans, std::initializer_list<const char*> slots, std::vector<double>& out) {
      for (const char* ch : chans) {
        if (!r.get("channel." + std::string(ch) + ".data.type")) continue;
        std::vector<double> v = read_raw(r, dir, ch, n);
        std::string slot = "";
        for (const char* sl : slots)
          if (slot.empty() && slot_defined(r, ch, sl)) slot = sl;
        const std::string unit = slot.empty() ? "V" : to_slot(r, ch, slot, v);
        if (unit != "m") fail(zip.path, 0, 0, "channel " + std::string(ch) + " has no calibration to metres in " + r.where);
        out.insert(out.end(), v.begin(), v.end());
        return true;
      }
      return false;
    };
    const bool piezo = height({"height", "head-height"}, {"calibrated", "nominal"}, c.height_piezo);
    const bool measured = height({"strainGaugeHeight", "capacitiveSensorHeight", "measuredHeight"}, {"nominal", "absolute", "calibrated"}, c.height_measured);
    if (!piezo && !measured) fail(zip.path, 0, 0, "missing channel: no height, strainGaugeHeight, capacitiveSensorHeight or measuredHeight in " + r.where);
    const double dur = r.maybe("force-segment-header.duration").value_or(0.0);
    for (std::size_t i = 0; i < n; ++i) c.time.push_back(t0 + dur * static_cast<double>(i) / static_cast<double>(n));
    t0 += dur;
    c.segment.insert(c.segment.end(), n, s);
  }
  if (names.empty()) fail(zip.path, 0, 0, "no segments/0/segment-header.properties in the archive");
  c.header["segments"] = segment_keys; // replaces a header.properties key of that name
  for (auto* col : {&c.height_piezo, &c.height_measured})
    if (col->size() != c.segment.size()) col->clear();
  assign_segments(c, names);
  return c;
}

} // namespace afm::io::detail
