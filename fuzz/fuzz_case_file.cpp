// libFuzzer target: the case-file reader, io::parse_case (TOML text -> model::Case, every
// value checked), then model::make_model on every case it accepts.
//
// The contract checked: any input either gives a Case or throws std::invalid_argument (no
// other exception, crash, leak or hang); an accepted Case holds only finite numbers (an
// "inf" that passed would be silent nonsense, issue 15 item 3); make_model either throws
// std::invalid_argument or gives finite dimensionless groups and positive finite scales.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "fuzz_check.hpp"
#include "io/case_file.hpp"
#include "model/model.hpp"

namespace {

bool finite(double x) { return std::isfinite(x); }
bool finite(const std::optional<double>& x) { return !x || std::isfinite(*x); }

void check_wall(const afm::model::WallSpec& w) {
  FUZZ_CHECK(finite(w.tip_radius) && finite(w.tip_semi_axis_radial) &&
                 finite(w.tip_semi_axis_vertical),
             "accepted case with a non-finite tip length");
  FUZZ_CHECK(finite(w.w0) && finite(w.delta_a) && finite(w.hamaker),
             "accepted case with a non-finite potential parameter");
}

void check_case(const afm::model::Case& c) {
  FUZZ_CHECK(!c.name.empty(), "accepted case without a name");
  const auto& s = c.shell;
  FUZZ_CHECK(finite(s.radius) && s.radius > 0, "accepted case with a bad radius");
  FUZZ_CHECK(finite(s.youngs_modulus) && finite(s.thickness) &&
                 finite(s.area_dilatation_modulus) && finite(s.bending_modulus),
             "accepted case with a non-finite modulus or thickness");
  FUZZ_CHECK(finite(s.poisson_ratio) && finite(s.mooney_rivlin_b) && finite(s.skalak_c) &&
                 finite(s.surface_tension),
             "accepted case with a non-finite shell parameter");
  FUZZ_CHECK(finite(c.fluid.polytropic_exponent) && finite(c.fluid.ambient_pressure),
             "accepted case with a non-finite fluid parameter");
  check_wall(c.cantilever);
  check_wall(c.substrate);
  const auto& r = c.run;
  FUZZ_CHECK(finite(r.max_deformation) && r.max_deformation > 0,
             "accepted case with a bad max_deformation");
  FUZZ_CHECK(finite(r.max_force), "accepted case with a non-finite max_force");
  FUZZ_CHECK(finite(r.tolerance) && r.tolerance > 0, "accepted case with a bad tolerance");
  FUZZ_CHECK(r.points >= 2, "accepted case with fewer than 2 points");
  for (double d : r.snapshots) FUZZ_CHECK(finite(d), "accepted case with a non-finite snapshot");
}

void check_model(const afm::model::Model& m) {
  const auto& g = m.groups;
  FUZZ_CHECK(finite(g.kb_hat) && finite(g.PA_hat) && finite(g.gamma_hat) && finite(g.W0_hat) &&
                 finite(g.A_hat) && finite(g.dA_hat),
             "make_model gave a non-finite dimensionless group");
  FUZZ_CHECK(finite(m.scales.length) && m.scales.length > 0 && finite(m.scales.tension) &&
                 m.scales.tension > 0,
             "make_model gave a bad scale");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  afm::model::Case c;
  try {
    c = afm::io::parse_case(text, "fuzz.toml");
  } catch (const std::invalid_argument& e) {
    if (fuzz_verbose()) std::fprintf(stderr, "rejected: %s\n", e.what());
    return 0; // the documented rejection
  }
  check_case(c);
  try {
    check_model(afm::model::make_model(c));
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
