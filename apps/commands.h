// The subcommands of the pianohands program; each Add* registers one on the app.
#pragma once

#include <CLI/CLI.hpp>

namespace ph::apps {

// Each function adds one subcommand with its flags and a callback that does the work. The
// callbacks throw ph::Error on bad input; main prints it and exits non-zero.
void AddInfoCommand(CLI::App& app);
void AddRenderObjCommand(CLI::App& app);
void AddFingeringCommand(CLI::App& app);
void AddMotionCommand(CLI::App& app);
void AddMetricsCommand(CLI::App& app);
void AddThurstoneCommand(CLI::App& app);
void AddMidiCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);

}  // namespace ph::apps
