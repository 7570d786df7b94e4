// The main() of a bench program: CLI11 parsing, then the run with its errors reported.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <type_traits>

#include "nearfar/util/error.h"

namespace nearfar {

// A CLI11 check that an option's number is at least `min`; shown as ">=min" in --help.
template <typename T>
CLI::Validator at_least(T min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        T value{};
        if (!CLI::detail::lexical_cast(text, value)) return concat("'", text, "' is not a number");
        return value >= min ? std::string() : concat("must be at least ", min, ", got ", text);
      },
      concat(">=", min));
}

// Declares a numeric option of at least `min`, its default shown in --help.
template <typename T>
CLI::Option* add_number_option(CLI::App& app, const std::string& name, T& value,
                               const std::string& help, std::type_identity_t<T> min) {
  return app.add_option(name, value, help)->check(at_least(min))->capture_default_str();
}

// The main() of a bench program: Options holds its options with their defaults,
// add_options(app, options) declares them (and the program's description) to CLI11, and
// run(options) runs the bench. Parses argv (--help prints the options and returns 0; a bad or
// missing option prints CLI11's message and returns its non-zero code), then returns
// run(options); an exception from the run is printed as "error: ..." and returns 1.
template <typename Options, typename AddOptions, typename Run>
int bench_main(int argc, char** argv, const AddOptions& add_options, const Run& run) {
  CLI::App app;
  Options options;
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace nearfar
