#pragma once
// The devre command line as a function (app.cc), so that the executable's main.cc includes nothing.

namespace devre::cli {

// Parses argv and runs the chosen subcommand, then exits with its code once the logs are flushed;
// --help and --version return 0 and a usage error 2, without running one.
int run(int argc, char** argv);

}  // namespace devre::cli
