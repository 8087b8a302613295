#pragma once
// The command line of the project's programs (src/apps, bench): a small non-template front to
// CLI11, compiled once (command_line.cpp, library sph_command_line) so that a program does not
// compile CLI11's templates again. The conventions:
// - bad input prints one line "<program>: error: <what>" and exits with status 2;
// - --help prints the options and exits with status 0;
// - a flag shows its default in --help when show_default() is called.
//
//   CommandLine cl{"Sedov-Taylor point blast", "sedov_blast"};
//   cl.add("--dim", dim, "dimension: 2 or 3").choices({2, 3}).show_default();
//   if (auto exit_code = cl.parse(argc, argv)) return *exit_code;
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace sph::examples {

/// Exit code for bad command-line input.
inline constexpr int bad_input = 2;

/// A flag value the parser accepted but the program refuses; what() is "<flag>: <why>".
class FlagValueError : public std::runtime_error {
 public:
  FlagValueError(const std::string& flag, const std::string& why) : std::runtime_error(flag + ": " + why) {}
};

class CommandLine {
 public:
  /// One flag, for its further settings (each returns the flag, so they chain).
  class Option {
   public:
    /// The value must be one of these.
    Option& choices(const std::vector<std::string>& allowed);
    Option& choices(std::initializer_list<long long> allowed);
    /// Every value (each element of a list) must lie in [lo, hi].
    Option& range(double lo, double hi);
    /// The value must be a number > 0.
    Option& positive();
    /// The value must name an existing file.
    Option& existing_file();
    /// A list flag: the values are given separated by c ("--n 1e4,1e5").
    Option& delimiter(char c);
    /// --help shows the value the variable holds when the flag is declared.
    Option& show_default();
    Option& description(const std::string& text);
    /// The flag may be given without a value, which then means `value`; `text` names the value
    /// in --help (e.g. "[ALPHA_U|true|false]").
    Option& optional_value(const std::string& value, const std::string& text);

   private:
    friend class CommandLine;
    explicit Option(CLI::Option* o) : opt_(o) {}
    CLI::Option* opt_;
  };

  CommandLine(const std::string& description, const std::string& program);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  /// A flag with a value, read into `v` (which holds the default); an optional stays empty when
  /// the flag is not given, a list takes the values given.
  Option add(const std::string& name, int& v, const std::string& help);
  Option add(const std::string& name, long& v, const std::string& help);
  Option add(const std::string& name, long long& v, const std::string& help);
  Option add(const std::string& name, unsigned long& v, const std::string& help);
  Option add(const std::string& name, unsigned long long& v, const std::string& help);
  Option add(const std::string& name, double& v, const std::string& help);
  Option add(const std::string& name, bool& v, const std::string& help);
  Option add(const std::string& name, std::string& v, const std::string& help);
  Option add(const std::string& name, std::optional<double>& v, const std::string& help);
  Option add(const std::string& name, std::optional<long long>& v, const std::string& help);
  Option add(const std::string& name, std::vector<int>& v, const std::string& help);
  Option add(const std::string& name, std::vector<double>& v, const std::string& help);
  Option add(const std::string& name, std::vector<std::string>& v, const std::string& help);
  /// A flag without a value: `v` becomes true when it is given.
  Option flag(const std::string& name, bool& v, const std::string& help);
  /// A flag declared before (to change its description).
  Option get(const std::string& name);

  /// Whether the flag was given on the command line (after parse).
  bool given(const std::string& name) const;
  const std::string& program() const { return program_; }

  /// Parse the command line. Returns nothing when the program goes on; else the exit code, after
  /// printing the help (0) or one error line (bad_input).
  std::optional<int> parse(int argc, char** argv);

 private:
  std::string program_;
  CLI::App* app_;
};

}  // namespace sph::examples
