// The help texts of `mechgen` (help.cpp): each command's, and the general one built from them.
#pragma once

#include <string>

namespace mechgen::cli {

struct CommandHelp {
  const char* name;      ///< e.g. "eval"
  const char* synopsis;  ///< the arguments and options after "mechgen <name> "
  const char* summary;   ///< one line: what the command does
  const char* details;   ///< the arguments and options, one a line, with their defaults; notes
};

/// The help of a command, or null for a name that is not a command.
const CommandHelp* command_help(const std::string& name);

/// What `mechgen <command> --help` prints: usage line, summary, details, exit codes.
std::string usage_text(const CommandHelp& command);

/// What `mechgen --help` prints: every command's usage line and summary, and the exit codes.
std::string general_help();

}  // namespace mechgen::cli
