#include "model/model.h"

#include "cap/microtubules.h"

#include <filesystem>

namespace tubule {

Model build_model(const Scene& scene) {
  Model model;
  model.scene = scene;
  auto seed = static_cast<std::uint64_t>(scene.scene.seed);
  std::filesystem::path dir = scene.source.empty() ? std::filesystem::path() : std::filesystem::path(scene.source).parent_path();
  // The network first: microtubules with layout = network lie along its fibers.
  if (scene.fibers) {
    Compartment compartment = scene.cell ? make_compartment(scene.cell->compartment, dir) : Compartment();
    model.fibers = build_fiber_network(*scene.fibers, std::move(compartment), seed);
  }
  if (scene.microtubules) {
    const std::vector<Fiber>* network = model.fibers ? &model.fibers->fibers : nullptr;
    model.microtubules = build_microtubules(*scene.microtubules, scene.scene.duration_s, seed,
                                            dir.empty() ? std::filesystem::path(".") : dir, network);
  }
  if (scene.assembly) model.assembly = build_assembly(*scene.assembly, seed);
  if (scene.dna) model.dna = build_dna(*scene.dna, seed);
  return model;
}

namespace {

void evaluate_positions(const Model& model, double t, Frame& out) {
  out.resize(0);
  if (model.assembly) evaluate_assembly(*model.assembly, t, out);
  if (model.dna) evaluate_dna(*model.dna, t, out);
  out.time_s = t;
}

}  // namespace

void evaluate(const Model& model, double t, Frame& out, const EvaluateOptions& options) {
  evaluate_positions(model, t, out);
  // Microtubules come last: their instance count changes with time, so they give their own velocities.
  if (!options.velocities) {
    if (model.microtubules) evaluate_cap(*model.microtubules, t, out, 0.0, options.defer_assembled);
    return;
  }
  double h = 0.5 / model.scene.scene.fps;
  Frame before, after;
  evaluate_positions(model, t - h, before);
  evaluate_positions(model, t + h, after);
  std::size_t n = out.size();
  out.vx.resize(n);
  out.vy.resize(n);
  out.vz.resize(n);
  auto inv = static_cast<float>(1.0 / (2.0 * h));
  for (std::size_t k = 0; k < n; ++k) {
    out.vx[k] = (after.px[k] - before.px[k]) * inv;
    out.vy[k] = (after.py[k] - before.py[k]) * inv;
    out.vz[k] = (after.pz[k] - before.pz[k]) * inv;
  }
  if (model.microtubules) evaluate_cap(*model.microtubules, t, out, h, options.defer_assembled);
}

Frame evaluate(const Model& model, double t, const EvaluateOptions& options) {
  Frame f;
  evaluate(model, t, f, options);
  return f;
}

}  // namespace tubule
