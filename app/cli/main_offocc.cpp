// wildocc-offocc: the OFFOcc subcommands of `wildocc` (train, infer, baseline,
// ablate), the one CLI executable that links LibTorch. `wildocc train …`
// runs it with the same arguments (main.cpp); it also runs on its own.
#include "app/cli/cli_app.h"
#include "app/cli/commands.h"

int main(int argc, char** argv) { return wildocc::cli::run_cli(argc, argv, wildocc::cli::add_offocc); }
