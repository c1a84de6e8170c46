// mechgen — model file → derived, optimised, emitted kernels. See `mechgen --help`.
#include "emit/emitter.hpp"
#include "load/loader.hpp"
#include "cli.hpp"
#include "help.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace {

/// Whether a message already starts with "FILE:LINE:COL: error:" (a model error a later stage
/// located itself): then it is printed as it is, so that every model error's first line starts
/// with its location.
bool starts_with_location(const std::string& message) {
  const size_t end = message.find(": error:");
  if (end == std::string::npos) return false;
  size_t i = end;
  for (int number = 0; number < 2; ++number) {  // ":COL", then ":LINE", read backwards
    size_t digits = 0;
    while (i > 0 && message[i - 1] >= '0' && message[i - 1] <= '9') --i, ++digits;
    if (digits == 0 || i == 0 || message[i - 1] != ':') return false;
    --i;
  }
  return i > 0 && message.find('\n') > end;
}

/// `mechgen <command> --help`: that command's usage on stdout (exit 0), or a usage error.
int print_command_help(const std::string& command) {
  const mechgen::cli::CommandHelp* help = mechgen::cli::command_help(command);
  if (!help) throw mechgen::cli::UsageError("unknown command '" + command + "'");
  std::cout << mechgen::cli::usage_text(*help);
  return mechgen::cli::success;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << mechgen::cli::general_help();
    return mechgen::cli::usage;
  }
  const std::string command = args.front();
  args.erase(args.begin());
  try {
    if (command == "help" || command == "--help" || command == "-h") {
      if (args.empty()) {
        std::cout << mechgen::cli::general_help();
        return mechgen::cli::success;
      }
      return print_command_help(args.front());
    }
    if (command == "version" || command == "--version") {
      std::cout << "mechgen " << mechgen::generator_version() << " (GiNaC " << GiNaC::version_major
                << '.' << GiNaC::version_minor << '.' << GiNaC::version_micro << ")\n";
      return mechgen::cli::success;
    }
    // `mechgen <command> --help` (or -h) anywhere among its arguments: that command's usage
    if (std::find(args.begin(), args.end(), "--help") != args.end() ||
        std::find(args.begin(), args.end(), "-h") != args.end())
      return print_command_help(command);
    if (command == "generate") return mechgen::cli::generate(args);
    if (command == "check") return mechgen::cli::check(args);
    if (command == "eval") return mechgen::cli::eval(args);
    if (command == "sample") return mechgen::cli::sample(args);
    if (command == "gcode") return mechgen::cli::gcode(args);
    if (command == "simulate") return mechgen::cli::simulate(args);
    if (command == "calibrate") return mechgen::cli::calibrate(args);
    if (command == "identify") return mechgen::cli::identify(args);
    throw mechgen::cli::UsageError("unknown command '" + command + "'");
  } catch (const mechgen::cli::UsageError& error) {
    const bool known = mechgen::cli::command_help(command) != nullptr;
    std::cerr << "mechgen: error: " << error.what() << " (see mechgen " << (known ? command + " " : "") << "--help)\n";
    return mechgen::cli::usage;
  } catch (const mechgen::ModelError& error) {
    std::cerr << error.formatted() << '\n';
    return mechgen::cli::bad_model;
  } catch (const mechgen::cli::IoError& error) {
    std::cerr << "mechgen: error: " << error.what() << '\n';
    return mechgen::cli::io_error;
  } catch (const std::filesystem::filesystem_error& error) {
    // any other filesystem failure is not the model file's fault either
    std::cerr << "mechgen: error: " << error.what() << '\n';
    return mechgen::cli::io_error;
  } catch (const std::exception& error) {
    if (starts_with_location(error.what())) std::cerr << error.what() << '\n';
    else std::cerr << "mechgen: error: " << error.what() << '\n';
    return mechgen::cli::bad_model;
  }
}
