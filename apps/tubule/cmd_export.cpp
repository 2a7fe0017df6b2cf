#include "commands.h"
#include "export/instance_csv.h"
#include "export/structure_writer.h"
#include "model/model.h"
#include "scene_loading.h"

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

namespace tubule::cli {

void add_export_command(CLI::App& app, GlobalOptions& global) {
  struct Opts {
    std::string scene;
    std::optional<std::int64_t> frame;
    std::optional<double> time;
    std::string format = "csv";
    std::string output = "-";
  };
  auto opts = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the instances of one frame of a scene: every molecule's transform, phase and nucleotide.\n"
                "CSV columns: mt,pf,row,subunit,x_nm,y_nm,z_nm,qw,qx,qy,qz,phase,nucleotide (-1 = not applicable).\n"
                "pdb / cif: one pseudo-atom (CA) per monomer for PyMOL or ChimeraX, in Angstrom: chain = protofilament,\n"
                "residue = 2 row + 1 (alpha) or 2 row + 2 (beta), B-factor = nucleotide (0 GDP, 1 GTP); PDB uses\n"
                "hybrid-36 beyond 99999 atoms / 9999 residues, mmCIF has no limits.\n"
                "Example: tubule export scenes/sphere-pillar.toml --frame 30 --format csv -o x.csv");
  cmd->add_option("scene", opts->scene, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  auto* frame = cmd->add_option("--frame", opts->frame, "frame index, from 0 at the scene's fps (default 0)");
  cmd->add_option("--time", opts->time, "scene time in seconds, instead of --frame")->excludes(frame);
  cmd->add_option("--format", opts->format, "output format")->check(CLI::IsMember({"csv", "pdb", "cif"}));
  cmd->add_option("-o,--output", opts->output, "output file, written atomically ('-' = standard output)");
  cmd->callback([opts, &global] {
    Scene scene = load_scene(opts->scene, global);
    double t = 0.0;
    if (opts->time) {
      t = *opts->time;
    } else if (opts->frame) {
      std::int64_t last = scene.frame_count() - 1;
      if (*opts->frame < 0 || *opts->frame > last)
        throw InputError({}, fmt::format("--frame {} is outside the animation: frames are 0 to {} ({} s at {} fps)",
                                         *opts->frame, last, scene.scene.duration_s, scene.scene.fps));
      t = scene.frame_time(*opts->frame);
    }
    Model model = build_model(scene);
    Frame f = evaluate(model, t);
    if (opts->format != "csv") {
      StructureFormat format = opts->format == "pdb" ? StructureFormat::Pdb : StructureFormat::Cif;
      if (opts->output == "-") {
        if (format == StructureFormat::Pdb) write_structure_pdb(f, std::cout);
        else write_structure_cif(f, std::cout);
      } else {
        write_structure_file(f, opts->output, format);
        if (!global.quiet) fmt::print(stderr, "wrote {} instances at t = {} s to {}\n", f.size(), t, opts->output);
      }
    } else if (opts->output == "-") {
      write_instance_csv(f, std::cout);
    } else {
      write_instance_csv_file(f, opts->output);
      if (!global.quiet) fmt::print(stderr, "wrote {} instances at t = {} s to {}\n", f.size(), t, opts->output);
    }
  });
}

}  // namespace tubule::cli
