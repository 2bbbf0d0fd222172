#pragma once
/// @file
/// `radavoid config --port DEV COMMAND...`: one host-link command to the
/// board (firmware/hostlink/host_command.hpp) and its reply, over the same
/// port as the log stream (the board's USB CDC port).

namespace radavoid::tools {

/// argv as for `radavoid config`; exit 0 when the board answered OK, 1 when
/// it refused (the reply says why), 2 for usage, port errors and time-outs.
int board_command_main(int argc, const char* const argv[]);

}  // namespace radavoid::tools
