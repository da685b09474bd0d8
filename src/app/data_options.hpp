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

/// Adds the options to `sub`, stored in `o`.
void add_data_options(CLI::App* sub, const std::shared_ptr<DataCli>& o);

/// The reader's options. Throws std::invalid_argument naming the option, the value and what is allowed.
analysis::DeformationOptions deformation_options(const DataCli& o);

} // namespace afm::app
