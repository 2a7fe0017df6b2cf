#include "commands.h"
#include "export/instance_csv.h"
#include "export/structure_writer.h"
#include "export_glb.h"
#include "frame_range.h"
#include "model/model.h"
#include "scene_loading.h"

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <vector>

namespace tubule::cli {

void add_export_command(CLI::App& app, GlobalOptions& global) {
  struct Opts {
    std::string scene;
    std::optional<std::int64_t> frame;
    std::optional<double> time;
    std::string format = "csv";
    std::string output = "-";
    std::string frames;  // FIRST:LAST (glb --animated)
    bool animated = false;
    std::string lod = "residues";
  };
  auto opts = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the instances of one frame of a scene: every molecule's transform, phase and nucleotide.\n"
                "CSV columns: mt,pf,row,subunit,x_nm,y_nm,z_nm,qw,qx,qy,qz,phase,nucleotide (-1 = not applicable).\n"
                "pdb / cif: one pseudo-atom (CA) per monomer for PyMOL or ChimeraX, in Angstrom: chain = protofilament,\n"
                "residue = 2 row + 1 (alpha) or 2 row + 2 (beta), B-factor = nucleotide (0 GDP, 1 GTP); PDB uses\n"
                "hybrid-36 beyond 99999 atoms / 9999 residues, mmCIF has no limits.\n"
                "glb: glTF 2.0 binary, one mesh per molecule template (at --lod) and colour; one static frame as\n"
                "EXT_mesh_gpu_instancing nodes, or with --animated --frames A:B one node per instance with a keyframe\n"
                "per frame (1 unit = 1 nm, +y up). The size is estimated first; too large a scene for a form is an\n"
                "error that says which form fits.\n"
                "Example: tubule export scenes/sphere-pillar.toml --frame 30 --format csv -o x.csv\n"
                "         tubule export scenes/fig14-dna.toml --format glb --animated --frames 0:119 -o dna.glb");
  cmd->add_option("scene", opts->scene, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  auto* frame = cmd->add_option("--frame", opts->frame, "frame index, from 0 at the scene's fps (default 0)");
  cmd->add_option("--time", opts->time, "scene time in seconds, instead of --frame")->excludes(frame);
  cmd->add_option("--format", opts->format, "output format")->check(CLI::IsMember({"csv", "pdb", "cif", "glb"}));
  cmd->add_option("-o,--output", opts->output, "output file, written atomically ('-' = standard output)");
  cmd->add_option("--frames", opts->frames, "FIRST:LAST frames, inclusive: one model each (pdb, cif) or one keyframe each (glb --animated)")->excludes(frame);
  cmd->add_flag("--animated", opts->animated, "glb: one node per instance with a keyframe per frame of --frames");
  cmd->add_option("--lod", opts->lod, "glb: level of detail of the meshes")
      ->check(CLI::IsMember({"atoms", "residues", "beads", "blob"}));
  cmd->callback([opts, &global] {
    Scene scene = load_scene(opts->scene, global);
    if (opts->format == "glb") {
      GlbRequest g;
      g.output = opts->output;
      g.animated = opts->animated;
      g.lod = opts->lod;
      std::int64_t count = scene.frame_count();
      if (!opts->frames.empty()) {
        std::tie(g.first_frame, g.last_frame) = parse_frame_range(opts->frames, count);
      } else if (opts->animated) {
        g.first_frame = 0, g.last_frame = count - 1;
      } else if (opts->frame) {
        if (*opts->frame < 0 || *opts->frame >= count)
          throw InputError({}, fmt::format("--frame {} is outside the animation: frames are 0 to {}", *opts->frame, count - 1));
        g.first_frame = g.last_frame = *opts->frame;
      } else if (opts->time) {
        throw InputError({}, "--format glb takes frames (--frame N, or --animated --frames A:B), not --time");
      }
      export_glb(scene, g, global);
      return;
    }
    if (opts->animated || opts->lod != "residues")
      throw InputError({}, fmt::format("--animated and --lod are options of --format glb (not {})", opts->format));
    if (!opts->frames.empty()) {
      if (opts->format == "csv")
        throw InputError({}, "--frames writes several frames: one model each with --format pdb or cif (or glb); a CSV "
                             "holds one frame (--frame N), one file per frame");
      auto [first, last] = parse_frame_range(opts->frames, scene.frame_count());
      Model model = build_model(scene);
      std::vector<Frame> frames(static_cast<std::size_t>(last - first + 1));
      for (std::int64_t k = first; k <= last; ++k) evaluate(model, scene.frame_time(k), frames[static_cast<std::size_t>(k - first)]);
      StructureFormat format = opts->format == "pdb" ? StructureFormat::Pdb : StructureFormat::Cif;
      if (opts->output == "-") {
        if (format == StructureFormat::Pdb) write_structure_models_pdb(frames, std::cout);
        else write_structure_models_cif(frames, std::cout);
      } else {
        write_structure_models_file(frames, opts->output, format);
        if (!global.quiet)
          fmt::print(stderr, "wrote {} models (frames {} to {}) of {} instances to {}\n", frames.size(), first, last,
                     frames.front().size(), opts->output);
      }
      return;
    }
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
