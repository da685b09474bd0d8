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
  return one_after_another(spans.size(), [&](size_t i) {
    const BudgetScope scope(span_budget_, spans[i].max_steps);
    return integrate_state(p, spans[i].s_a, spans[i].s_b, y0[i], y_end[i]);
  });
}

SegmentResult SegmentIntegrator::integrate_sensitivities_batch(const SegmentProblem& p,
                                                               const std::vector<SegmentSpan>& spans,
                                                               const std::vector<Eigen::VectorXd>& y0,
                                                               std::vector<Eigen::VectorXd>& y_end,
                                                               std::vector<Eigen::MatrixXd>& Phi) {
  y_end.resize(spans.size());
  Phi.resize(spans.size());
  return one_after_another(spans.size(), [&](size_t i) {
    const BudgetScope scope(span_budget_, spans[i].max_steps);
    return integrate_sensitivities(p, spans[i].s_a, spans[i].s_b, y0[i], y_end[i], Phi[i]);
  });
}

} // namespace afm::shooting
