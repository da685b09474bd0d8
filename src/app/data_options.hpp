#pragma once
// The options every command reading DATA (issue 11 item 5) takes, as `afmshell import` spells
// them: --spring-constant, --sensitivity, --format, --contact-point, --contact-method.
#include <memory>
#include <string>
#include <CLI/CLI.hpp>

#include "analysis/deformation_data.hpp"

namespace afm::app {

struct DataCli {
  std::string spring_constant, sensitivity, format, contact_point;
  std::string contact_method = "auto";
};

/// --sensitivity: "50 nm/V", "0.05 um/V", "5e-8 m/V" or a bare number in m/V, > 0. Throws
/// std::invalid_argument naming the option, the value and what is allowed.
double parse_sensitivity(const std::string& text);

/// Adds the options to `sub`, stored in `o`.
void add_data_options(CLI::App* sub, const std::shared_ptr<DataCli>& o);

/// The reader's options. Throws std::invalid_argument naming the option, the value and what is allowed.
analysis::DeformationOptions deformation_options(const DataCli& o);

} // namespace afm::app
