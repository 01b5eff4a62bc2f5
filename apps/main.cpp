// The pianohands command-line program: subcommands on top of the modules.
#include <cstdio>
#include <exception>

#include "apps/commands.h"
#include "core/error.h"

#ifndef PH_VERSION
#define PH_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"pianohands: turns a piano score into a movie of two arms and hands playing it."};
  app.set_version_flag("--version", PH_VERSION);
  app.require_subcommand(1);
  ph::apps::AddInfoCommand(app);
  ph::apps::AddRenderObjCommand(app);
  ph::apps::AddFingeringCommand(app);
  ph::apps::AddMotionCommand(app);
  ph::apps::AddMetricsCommand(app);
  ph::apps::AddThurstoneCommand(app);
  ph::apps::AddMidiCommand(app);
  ph::apps::AddRenderCommand(app);
  ph::apps::AddExportCommand(app);
  ph::apps::AddCompareCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ph::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
