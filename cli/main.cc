#include "cli/cli.h"

int main(int argc, char** argv) { return vidx::RunCliMain(argc, argv); }
