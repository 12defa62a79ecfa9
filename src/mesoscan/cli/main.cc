#include "mesoscan/cli/command.h"

int main(int argc, char** argv) { return mesoscan::RunMain(argc, argv); }
