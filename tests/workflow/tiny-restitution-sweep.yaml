# A sweep of constant restitution e = 0.7, 0.85, 0.95 shrunk to seconds, two seeds each (the
# kick calibrated per e for T = 1, so that the seeds of a point share it and form an ensemble),
# with the sweep report (T, Z, G, flow-field ratio, S_perp against epsilon) and its
# report.html. For workflow.sweep_report and workflow.report_html; its numbers mean nothing.
study: tiny-restitution-sweep

x-point: &point {particles: 400, packing: 0.5, restitution: constant, forcing: white-noise,
                 initial-temperature: 1.0, equilibrate: 20, frames: 24, frame-interval: 0.5}
x-kick: &kick {method: kick, target: 1.0}
x-calibration: &calibration {particles: 400, packing: 0.5, restitution: constant, forcing: white-noise,
                             target-temperature: 1.0, initial-temperature: 1.0, equilibrate: 20,
                             frames: 2, frame-interval: 1}
x-points: &points [e0.70, e0.85, e0.95]

calibrations:
  kick-e0.70: {<<: *kick, seed: 70, sim: {<<: *calibration, epsilon: 0.70}}
  kick-e0.85: {<<: *kick, seed: 85, sim: {<<: *calibration, epsilon: 0.85}}
  kick-e0.95: {<<: *kick, seed: 95, sim: {<<: *calibration, epsilon: 0.95}}

runs:
  e0.70: {seed: 700, seeds: 2, sim: {<<: *point, epsilon: 0.70, kick: {calibrated: kick-e0.70}}}
  e0.85: {seed: 850, seeds: 2, sim: {<<: *point, epsilon: 0.85, kick: {calibrated: kick-e0.85}}}
  e0.95: {seed: 950, seeds: 2, sim: {<<: *point, epsilon: 0.95, kick: {calibrated: kick-e0.95}}}

analyses:
  pressure: {command: pressure, runs: *points, options: [--skip, 1]}
  vortex: {command: vortex, runs: *points, options: [--extent, 6, --bin, 1, --lag, 0.0]}
  structure: {command: structure, runs: *points}
  corr: {command: corr, runs: *points}

figures:
  correlations: {command: corr, results: [corr]}
  G-vs-epsilon: {command: pressure, results: [pressure], options: [--x, epsilon]}

report: {kind: sweep, parameter: epsilon, pressure: pressure, vortex: vortex, structure: structure,
         structure_fit_k_max: 1.0}
