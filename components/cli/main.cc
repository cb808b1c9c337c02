// devre: the DEVRE command line (app.cc). The executable's one source is this call, so that it
// compiles in an instant once the libraries are built; the command line compiles beside them.
#include "app.h"

int main(int argc, char** argv) { return devre::cli::run(argc, argv); }
