// afmshell: AFM compression of coated microbubbles and capsules (Lytra et al., Soft Matter
// 2020). See README.md and `afmshell --help`.
#include <cstdio>
#include <iostream>
#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "afmshell: simulates an AFM cantilever compressing a coated microbubble or capsule\n"
      "(axisymmetric elastic thin shell, disjoining-pressure contact, gas or liquid inside)."};
  app.require_subcommand(1);
  afm::app::add_registered_commands(app);
  std::setvbuf(stdout, nullptr, _IOLBF, 0); // every printed line survives a kill
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code(); // a subcommand's own 0/2/3/4
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2; // --help is 0; every usage error is bad input
  } catch (const std::exception& e) {
    std::cerr << "afmshell: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
