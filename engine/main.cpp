#include "engine/cli.hpp"

int main(int argc, char** argv) { return hysim::engine::run_cli(argc, argv); }
