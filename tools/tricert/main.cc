// tricert: the command-line program (tools/tricert/cli.h).

#include "tools/tricert/cli.h"

int main(int argc, char** argv) { return tricert::cli::Main(argc, argv); }
