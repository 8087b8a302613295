// Fuzz harness: the command-line parsers (src/apps/common: CommandLine, the CLI11 front; the
// flags every hydro example program shares, add_hydro_flags and check_hydro_flags; the states
// RHO,V,P of parse_state) and the flags of `sph run` and `sph ic` as src/apps/sph.cpp declares
// them. The input is the argument list, one argument a line; its first byte picks the program.
// Every outcome must be a parse that goes on, --help (status 0) or one error line (status 2),
// or a FlagValueError; anything else (a crash, a sanitizer report, another exception) is a failure.
// The output directory of the example flags is always a scratch directory (check_hydro_flags
// creates it), never a name from the input.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "common/command_line.hpp"
#include "common/hydro_run.hpp"

namespace {

using namespace sph::examples;

std::vector<std::string> arguments(const std::uint8_t* data, std::size_t size, const char* program) {
  std::vector<std::string> args{program};
  std::string cur;
  for (std::size_t k = 1; k < size; ++k) {
    const char c = static_cast<char>(data[k]);
    if (c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) args.push_back(cur);
  return args;
}

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_command_line: %s\n", what);
  std::abort();
}

/// Parse; the status must be nothing (go on), 0 (--help) or bad_input.
bool parse(CommandLine& cl, std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::optional<int> status = cl.parse(int(args.size()), argv.data());
  if (status && *status != 0 && *status != bad_input) broken("parse returned a status other than 0 and 2");
  return !status;
}

// `sph run` (src/apps/sph.cpp, cmd_run).
void sph_run(std::vector<std::string>& args) {
  CommandLine cl{"Run the problem a parameter file describes (SWIFT's layout)", "sph run"};
  std::string params, out = ".", restart;
  int threads = 0;
  cl.add("PARAMS", params, "the parameter file (YAML)");
  cl.add("--out", out, "output directory").show_default();
  cl.add("--threads", threads, "OpenMP threads (0: the OpenMP default)").show_default();
  cl.add("--restart", restart, "continue the run saved in this snapshot");
  parse(cl, args);
}

// `sph ic` (src/apps/sph.cpp, cmd_ic): the flags, then the checks it makes before writing.
void sph_ic(std::vector<std::string>& args) {
  CommandLine cl{"Write the initial conditions of a built-in scene", "sph ic"};
  std::string scene, out, left, right;
  long long particles = 1440, n = 32;
  int dim = 3;
  std::optional<double> gamma, eta;
  cl.add("SCENE", scene, "scene").choices({"sod", "sedov", "gresho", "kelvin-helmholtz"});
  cl.add("--out", out, "the file to write");
  cl.add("--particles", particles, "sod: particles").show_default();
  cl.add("--left", left, "sod: left state RHO,V,P");
  cl.add("--right", right, "sod: right state RHO,V,P");
  cl.add("--gamma", gamma, "adiabatic index");
  cl.add("--dim", dim, "sedov: 2 or 3").choices({2, 3}).show_default();
  cl.add("--n", n, "particles per side").show_default();
  cl.add("--eta", eta, "h = eta (m/rho)^(1/D)");
  if (!parse(cl, args)) return;
  try {
    if (!left.empty()) parse_state("--left", left);
    if (!right.empty()) parse_state("--right", right);
  } catch (const FlagValueError&) {
  }
}

// The flags every hydro example program shares (common/hydro_run.hpp).
void hydro_example(std::vector<std::string>& args) {
  static const std::string scratch =
      (std::filesystem::temp_directory_path() / ("sph_fuzz_cli_" + std::to_string(::getpid()))).string();
  CommandLine cl{"an example program", "example"};
  HydroFlags f;
  add_hydro_flags(cl, f, "example");
  if (!parse(cl, args)) return;
  f.out = scratch;
  (void)check_hydro_flags(f);
}

// Every kind of flag CommandLine offers, with each of its checks.
void every_kind(std::vector<std::string>& args) {
  CommandLine cl{"every kind of flag", "kinds"};
  int i = 0;
  long l = 0;
  long long ll = 0;
  unsigned long ul = 0;
  unsigned long long ull = 0;
  double d = 0;
  bool b = false, fl = false;
  std::string s;
  std::optional<double> od;
  std::optional<long long> oll;
  std::vector<int> vi;
  std::vector<double> vd;
  std::vector<std::string> vs;
  cl.add("--i", i, "int").choices({1, 2, 3});
  cl.add("--l", l, "long").range(-5, 5);
  cl.add("--ll", ll, "long long").show_default();
  cl.add("--ul", ul, "unsigned long");
  cl.add("--ull", ull, "unsigned long long");
  cl.add("--d", d, "double").positive();
  cl.add("--b", b, "bool");
  cl.add("--s", s, "string").choices({"a", "b"});
  cl.add("--file", s, "an existing file").existing_file();
  cl.add("--od", od, "optional double").range(0, 1);
  cl.add("--oll", oll, "optional long long");
  cl.add("--vi", vi, "ints").delimiter(',');
  cl.add("--vd", vd, "doubles").delimiter(',').range(0, 10);
  cl.add("--vs", vs, "strings").delimiter(':');
  cl.add("--opt", s, "optional value").optional_value("1", "[X]");
  cl.flag("--flag", fl, "a flag");
  cl.get("--flag").description("a flag, described again");
  if (parse(cl, args)) (void)cl.given("--flag");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const unsigned which = size > 0 ? data[0] % 4 : 0;
  const char* names[] = {"sph run", "sph ic", "example", "kinds"};
  std::vector<std::string> args = arguments(data, size, names[which]);
  try {
    if (which == 0) sph_run(args);
    else if (which == 1) sph_ic(args);
    else if (which == 2) hydro_example(args);
    else every_kind(args);
  } catch (const FlagValueError&) {
  }
  return 0;
}
