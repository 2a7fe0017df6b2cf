#include "commands.h"
#include "scene/scene_io.h"

#include <iostream>

namespace tubule::cli {

void add_schema_command(CLI::App& app, GlobalOptions& /*global*/) {
  CLI::App* cmd = app.add_subcommand("schema", "Print the reference of every scene key (Markdown): type, unit, "
                                               "default and allowed range. docs/scene-format.md is its output.");
  cmd->callback([] { std::cout << scene_format_markdown(); });
}

}  // namespace tubule::cli
