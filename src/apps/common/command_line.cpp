// CLI11 behind the CommandLine front (command_line.hpp): the only translation unit of the
// programs that compiles CLI11.
#include "common/command_line.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <vector>

namespace sph::examples {

CommandLine::CommandLine(const std::string& description, const std::string& program)
    : program_(program), app_(new CLI::App(description, program)) {}

CommandLine::~CommandLine() { delete app_; }

CommandLine::Option& CommandLine::Option::choices(const std::vector<std::string>& allowed) {
  opt_->check(CLI::IsMember(allowed));
  return *this;
}

CommandLine::Option& CommandLine::Option::choices(std::initializer_list<long long> allowed) {
  opt_->check(CLI::IsMember(std::vector<long long>(allowed)));
  return *this;
}

CommandLine::Option& CommandLine::Option::range(double lo, double hi) {
  opt_->check(CLI::Range(lo, hi));
  return *this;
}

CommandLine::Option& CommandLine::Option::positive() {
  opt_->check(CLI::PositiveNumber);
  return *this;
}

CommandLine::Option& CommandLine::Option::existing_file() {
  opt_->check(CLI::ExistingFile);
  return *this;
}

CommandLine::Option& CommandLine::Option::delimiter(char c) {
  opt_->delimiter(c);
  return *this;
}

CommandLine::Option& CommandLine::Option::show_default() {
  opt_->capture_default_str();
  return *this;
}

CommandLine::Option& CommandLine::Option::description(const std::string& text) {
  opt_->description(text);
  return *this;
}

CommandLine::Option& CommandLine::Option::optional_value(const std::string& value, const std::string& text) {
  opt_->expected(0, 1)->default_str(value)->option_text(text);
  return *this;
}

#define SPH_COMMAND_LINE_ADD(T)                                                                  \
  CommandLine::Option CommandLine::add(const std::string& name, T& v, const std::string& help) { \
    return Option(app_->add_option(name, v, help));                                              \
  }
SPH_COMMAND_LINE_ADD(int)
SPH_COMMAND_LINE_ADD(long)
SPH_COMMAND_LINE_ADD(long long)
SPH_COMMAND_LINE_ADD(unsigned long)
SPH_COMMAND_LINE_ADD(unsigned long long)
SPH_COMMAND_LINE_ADD(double)
SPH_COMMAND_LINE_ADD(bool)
SPH_COMMAND_LINE_ADD(std::string)
SPH_COMMAND_LINE_ADD(std::optional<double>)
SPH_COMMAND_LINE_ADD(std::optional<long long>)
SPH_COMMAND_LINE_ADD(std::vector<int>)
SPH_COMMAND_LINE_ADD(std::vector<double>)
SPH_COMMAND_LINE_ADD(std::vector<std::string>)
#undef SPH_COMMAND_LINE_ADD

CommandLine::Option CommandLine::flag(const std::string& name, bool& v, const std::string& help) {
  return Option(app_->add_flag(name, v, help));
}

CommandLine::Option CommandLine::get(const std::string& name) { return Option(app_->get_option(name)); }

bool CommandLine::given(const std::string& name) const { return app_->count(name) > 0; }

std::optional<int> CommandLine::parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app_->help().c_str());
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program_.c_str(), e.what());
    return bad_input;
  }
  return std::nullopt;
}

}  // namespace sph::examples
