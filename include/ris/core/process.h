// Running another program: without a shell (the arguments are never parsed), its output thrown away.
#pragma once

#include <string>
#include <vector>

namespace ris {

/// Runs `argv` (argv[0] found on PATH, or a path) with standard output and error to /dev/null, and waits for it.
/// Returns its exit status, 128 + the signal when a signal ended it, or -1 when it could not be started (not
/// installed, not executable). Throws InputError for an empty `argv`.
int run_quietly(const std::vector<std::string>& argv);
/// The same with standard output and error written to the file `log` (created or truncated), for a program whose
/// messages say how it went. Throws EnvironmentError naming `log` when it cannot be written.
int run_logged(const std::vector<std::string>& argv, const std::string& log);

}  // namespace ris
