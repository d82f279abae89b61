#include "cli.h"

int main(int argc, char** argv) { return racsim::app::main_cli(argc, argv); }
