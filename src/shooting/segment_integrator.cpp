#include "shooting/segment_integrator.hpp"

#include <stdexcept>

namespace afm::shooting {

std::unique_ptr<SegmentIntegrator> make_integrator(const std::string& name, const IntegratorSettings& settings) {
  if (name == "cvodes") return make_cvodes_integrator(settings);
  if (name == "odeint") return make_odeint_integrator(settings);
  throw std::invalid_argument("integrator \"" + name + "\" is not available; allowed: cvodes, odeint");
}

SegmentResult SegmentIntegrator::integrate_states_batch(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                                        const std::vector<Eigen::VectorXd>& y0,
                                                        std::vector<Eigen::VectorXd>& y_end) {
  y_end.resize(spans.size());
  SegmentResult total;
  for (size_t i = 0; i < spans.size(); ++i) {
    SegmentResult r = integrate_state(p, spans[i].s_a, spans[i].s_b, y0[i], y_end[i]);
    total.steps += r.steps;
    if (r.status != 0) {
      r.segment = static_cast<int>(i);
      r.steps = total.steps;
      return r;
    }
  }
  return total;
}

SegmentResult SegmentIntegrator::integrate_sensitivities_batch(const SegmentProblem& p,
                                                               const std::vector<SegmentSpan>& spans,
                                                               const std::vector<Eigen::VectorXd>& y0,
                                                               std::vector<Eigen::VectorXd>& y_end,
                                                               std::vector<Eigen::MatrixXd>& Phi) {
  y_end.resize(spans.size());
  Phi.resize(spans.size());
  SegmentResult total;
  for (size_t i = 0; i < spans.size(); ++i) {
    SegmentResult r = integrate_sensitivities(p, spans[i].s_a, spans[i].s_b, y0[i], y_end[i], Phi[i]);
    total.steps += r.steps;
    if (r.status != 0) {
      r.segment = static_cast<int>(i);
      r.steps = total.steps;
      return r;
    }
  }
  return total;
}

} // namespace afm::shooting
