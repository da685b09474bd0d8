#include "app/run_overrides.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "io/case_file.hpp"
#include "io/units.hpp"

namespace afm::app {
namespace {

[[noreturn]] void bad(std::string_view option, const std::string& value, std::string_view rule) {
  throw std::invalid_argument("--" + std::string(option) + " " + io::printable(value) + ": " + std::string(rule));
}

int integer(std::string_view option, const std::string& text) {
  long long n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n < -1000000000LL || n > 1000000000LL)
    bad(option, text, "must be an integer");
  return static_cast<int>(n);
}

double number(std::string_view option, const std::string& text) {
  double x = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x))
    bad(option, text, "must be a finite number");
  return x;
}

} // namespace

void apply_overrides(model::Case& c, const RunOverrides& o) {
  if (o.solver == "shooting") c.run.solver = model::SolverKind::Shooting;
  else if (o.solver == "fem") c.run.solver = model::SolverKind::Fem;
  else if (!o.solver.empty()) bad("solver", o.solver, "allowed: shooting, fem");
  if (o.integrator == "cvodes" || o.integrator == "odeint") c.run.integrator = o.integrator;
  else if (!o.integrator.empty()) bad("integrator", o.integrator, "allowed: cvodes, odeint");
  if (o.continuation == "natural") c.run.continuation = model::ContinuationKind::Natural;
  else if (o.continuation == "arclength") c.run.continuation = model::ContinuationKind::Arclength;
  else if (!o.continuation.empty()) bad("continuation", o.continuation, "allowed: natural, arclength");
  if (!o.elements.empty() && c.run.solver != model::SolverKind::Fem)
    bad("elements", o.elements, "applies to the FEM only (--solver fem, or solver = \"fem\" in [run])");
  if (!o.points.empty()) c.run.points = integer("points", o.points);
  if (!o.tolerance.empty()) c.run.tolerance = number("tolerance", o.tolerance);
  if (!o.segments.empty()) c.run.segments = integer("segments", o.segments);
  if (!o.elements.empty()) c.run.segments = integer("elements", o.elements);
  if (!o.max_solves.empty()) c.run.max_solves = integer("max-solves", o.max_solves);
  if (!o.time_limit.empty()) c.run.time_limit = io::parse_quantity(o.time_limit, io::Dimension::Time, "--time-limit");
  if (!o.solve_time_limit.empty())
    c.run.solve_time_limit = io::parse_quantity(o.solve_time_limit, io::Dimension::Time, "--solve-time-limit");
  io::check_run(c.run, [&](std::string_view key) {
    if (key == "points" && !o.points.empty()) return "--points " + o.points;
    if (key == "tolerance" && !o.tolerance.empty()) return "--tolerance " + o.tolerance;
    if (key == "segments" && !o.elements.empty()) return "--elements " + o.elements;
    if (key == "segments" && !o.segments.empty()) return "--segments " + o.segments;
    if (key == "max_solves" && !o.max_solves.empty()) return "--max-solves " + o.max_solves;
    if (key == "time_limit" && !o.time_limit.empty()) return "--time-limit " + o.time_limit;
    if (key == "solve_time_limit" && !o.solve_time_limit.empty()) return "--solve-time-limit " + o.solve_time_limit;
    return "case file " + c.source + ": [run] " + std::string(key) + " (with the command line's --solver)";
  });
}

} // namespace afm::app
