#pragma once

namespace sov::daemon {

/// `sovd replay REC [flags]`; returns the process exit code (0 ok, 2 bad input, 1 failure).
int replay_command(int argc, const char* const* argv);

}  // namespace sov::daemon
