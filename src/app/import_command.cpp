// `afmshell import FILE --out DIR`: a measured force curve into SI force_distance.csv and
// import.json; with --case also baseline, contact point and deformation.csv.
#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/contact_point.hpp"
#include "analysis/deformation_data.hpp"
#include "app/commands.hpp"
#include "app/data_options.hpp"
#include "io/case_file.hpp"
#include "io/force_curve.hpp"
#include "io/import_text.hpp"
#include "io/import_writer.hpp"
#include "io/results_writer.hpp"
#include "io/units.hpp"

namespace afm::app {
namespace {

struct ImportCli {
  std::string file, out, format, case_path, spring_constant, sensitivity, contact_point;
  std::string contact_method = "auto";
  std::string height = "auto";
  bool quiet = false;
};

bool symmetric(const model::Case& c) {
  const auto& a = c.cantilever;
  const auto& b = c.substrate;
  return a.shape == model::WallShape::Flat && b.shape == model::WallShape::Flat && a.potential == b.potential &&
         a.w0 == b.w0 && a.delta_a == b.delta_a && a.hamaker == b.hamaker;
}

nlohmann::json contact_json(const analysis::ContactResult& r, const model::Case& cs, const std::string& case_path) {
  const bool sym = symmetric(cs);
  nlohmann::json j;
  j["case"] = case_path;
  j["arrangement"] = sym ? "symmetric" : "asymmetric";
  j["method"] = r.method;
  j["contact_height_m"] = r.contact_height;
  j["contact_uncertainty_m"] = r.contact_uncertainty;
  j["baseline_offset_N"] = r.baseline_offset;
  j["baseline_slope_N_per_m"] = r.baseline_slope;
  j["noise_N"] = r.noise;
  j["fitted_points"] = r.fitted_points;
  j["travel_sign"] = r.travel_sign;
  j["deformation"] = {
      {"file", "deformation.csv"},
      {"rows", r.delta_c.size()},
      {"contact_row", r.contact_row},
      {"quantity", "Delta_C: cantilever travel after the contact point minus the deflection F/k, the shell's total "
                   "deformation (both poles), as curve.csv's delta_c_m; approach rows in file order, negative before contact"},
      {"per_pole_factor", sym ? nlohmann::json(0.5) : nlohmann::json(nullptr)}};
  return j;
}

int run_import(const ImportCli& o) {
  io::ImportOptions opt;
  opt.format = o.format;
  if (!o.spring_constant.empty()) {
    opt.spring_constant = io::parse_quantity(o.spring_constant, io::Dimension::Tension, "--spring-constant");
    if (!(*opt.spring_constant > 0)) throw std::invalid_argument("--spring-constant " + o.spring_constant + ": allowed: > 0 (N/m)");
  }
  if (!o.sensitivity.empty()) opt.sensitivity = parse_sensitivity(o.sensitivity);
  if (o.case_path.empty() && (!o.contact_point.empty() || o.contact_method != "auto"))
    throw std::invalid_argument("--contact-point and --contact-method need --case CASE (deformation.csv is written with it)");
  if (o.height != "auto" && o.height != "piezo" && o.height != "measured")
    throw std::invalid_argument("--height " + o.height + ": allowed: auto, piezo, measured");

  io::ForceCurve curve = io::read_force_file(o.file, opt);
  nlohmann::json meta = io::import_json(curve);
  std::string deformation;
  std::optional<analysis::ContactResult> contact;
  if (!o.case_path.empty()) {
    const model::Case cs = io::read_case(o.case_path);
    std::optional<double> given;
    if (!o.contact_point.empty()) given = io::parse_quantity(o.contact_point, io::Dimension::Length, "--contact-point");
    const analysis::ContactOptions co = analysis::contact_options_for(cs, o.contact_method, given);
    io::ForceCurve view = curve;
    if (o.height == "piezo" && view.height_piezo.empty()) throw std::invalid_argument(o.file + ": --height piezo: the file has no piezo height");
    if (o.height == "measured") {
      if (view.height_measured.empty()) throw std::invalid_argument(o.file + ": --height measured: the file has no measured height");
      view.height_piezo.clear();
    }
    contact = analysis::baseline_and_contact(view, co);
    meta["contact"] = contact_json(*contact, cs, o.case_path);
    meta["contact"]["height_column"] = view.height_piezo.empty() ? "height_measured_m" : "height_piezo_m";
    deformation = io::deformation_csv(contact->delta_c, contact->force);
  }
  const std::string csv = io::force_distance_csv(curve);
  std::filesystem::create_directories(o.out);
  const std::filesystem::path dir(o.out);
  io::write_text_atomically((dir / "force_distance.csv").string(), csv);
  if (contact) io::write_text_atomically((dir / "deformation.csv").string(), deformation);
  // Header values are the file's bytes: JPK properties are Latin-1, so invalid UTF-8 is replaced.
  const std::string json_text = meta.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  io::write_text_atomically((dir / "import.json").string(), json_text);
  if (!o.quiet) {
    std::cout << o.file << ": " << curve.format << ", " << curve.points() << " points in " << curve.segments.size() << " segments";
    if (curve.spring_constant) std::cout << ", k = " << *curve.spring_constant << " N/m";
    if (curve.sensitivity) std::cout << ", sensitivity = " << *curve.sensitivity << " m/V";
    std::cout << "\n";
    if (contact)
      std::cout << "contact point (" << contact->method << "): height " << contact->contact_height << " m +- "
                << contact->contact_uncertainty << " m, tilt " << contact->baseline_slope << " N/m, noise "
                << contact->noise << " N\n";
    std::cout << "wrote " << (dir / "force_distance.csv").string() << (contact ? ", deformation.csv" : "") << ", import.json\n";
  }
  return 0;
}

} // namespace

namespace {
void add_import_command(CLI::App& app) {
  auto o = std::make_shared<ImportCli>();
  CLI::App* sub = app.add_subcommand(
      "import", "Read a measured force curve (afmformats .tab, JPK .jpk-force or text export, AFM Workshop CSV, "
                "NT-MDT Nova text, plain CSV/TSV with units in the column names): writes DIR/force_distance.csv (SI) "
                "and DIR/import.json; with --case also the baseline, the contact point and DIR/deformation.csv "
                "(delta_c_m, force_N). Exit code 2 for a bad file (nothing is written).");
  sub->add_option("file", o->file, "the instrument's export")->required();
  sub->add_option("--out,-o", o->out, "output directory")->required();
  sub->add_option("--format", o->format, "tab | jpk-force | jpk-txt | workshop | ntmdt | plain (default: detected)");
  sub->add_option("--spring-constant", o->spring_constant, "cantilever spring constant, N/m (\"0.05 N/m\" or 0.05); overrides the file's");
  sub->add_option("--sensitivity", o->sensitivity, "deflection sensitivity (InvOLS), m/V (\"50 nm/V\" or 5e-8); overrides the file's");
  sub->add_option("--case", o->case_path, "case file: also baseline, contact point and deformation.csv");
  sub->add_option("--contact-point", o->contact_point, "contact point as a height of the approach (\"3.2 um\"), instead of the search");
  sub->add_option("--contact-method", o->contact_method,
                  "auto (zero-force for an attractive-repulsive case, else fit) | fit (piecewise baseline + polynomial) | zero-force");
  sub->add_option("--height", o->height, "height Delta_C is measured with: auto (piezo, else measured) | piezo | measured");
  sub->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  sub->callback([o]() { run_import(*o); });
}

} // namespace

const bool registered = register_command(30, add_import_command);

} // namespace afm::app
