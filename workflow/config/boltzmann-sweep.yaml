# How strong a Boltzmann bath does the paper's flow-field ratio of 0.008 imply? With one
# particle re-drawn per collision our ratio is 0.053 (paper-full report). This sweep re-draws
# K = 1, 2, 4, 8, 12, 16, 24 particles per collision (gran-sim --bath-particles) at nu = 0.5
# and T = 1.05, the bath temperature calibrated for each K (a stronger bath needs a T_b closer
# to T), three seeds per K, and the flow field of the paper-full study's size and length. About
# 20 minutes on an idle 2-core machine. It ends in summary.md / summary.tsv (ratio
# against K, the power law fitted to it with its chi^2/dof, and the K at which the ratio
# reaches 0.008, by interpolation between the bracketing points where the law fails) and
# figures/flow-ratio.png.
study: boltzmann-sweep

x-common: &common {packing: 0.5, restitution: paper, forcing: boltzmann}
x-short: &short {<<: *common, particles: 1762, initial-temperature: 1.05, equilibrate: 100, frames: 20,
                 frame-interval: 1}
x-flow: &flow {<<: *common, particles: 28192, initial-temperature: 1.05, equilibrate: 3000, frames: 200,
               frame-interval: 0.5}
x-calibration: &calibration {method: search, option: bath-temperature, start: 1.5, target: 1.05, slope: 1.0}
x-vortex: &vortex [--extent, 10, --bin, 1, --lag, 0.0]

calibrations:
  bath-K1: {<<: *calibration, seed: 31, sim: {<<: *short, bath-particles: 1}}
  bath-K2: {<<: *calibration, seed: 32, sim: {<<: *short, bath-particles: 2}}
  bath-K4: {<<: *calibration, seed: 34, sim: {<<: *short, bath-particles: 4}}
  bath-K8: {<<: *calibration, seed: 38, sim: {<<: *short, bath-particles: 8}}
  bath-K12: {<<: *calibration, seed: 42, sim: {<<: *short, bath-particles: 12}}
  bath-K16: {<<: *calibration, seed: 46, sim: {<<: *short, bath-particles: 16}}
  bath-K24: {<<: *calibration, seed: 54, sim: {<<: *short, bath-particles: 24}}

runs:
  boltzmann-K1: {seed: 1100, seeds: 3, sim: {<<: *flow, bath-particles: 1, bath-temperature: {calibrated: bath-K1}}}
  boltzmann-K2: {seed: 1200, seeds: 3, sim: {<<: *flow, bath-particles: 2, bath-temperature: {calibrated: bath-K2}}}
  boltzmann-K4: {seed: 1400, seeds: 3, sim: {<<: *flow, bath-particles: 4, bath-temperature: {calibrated: bath-K4}}}
  boltzmann-K8: {seed: 1800, seeds: 3, sim: {<<: *flow, bath-particles: 8, bath-temperature: {calibrated: bath-K8}}}
  boltzmann-K12: {seed: 2200, seeds: 3, sim: {<<: *flow, bath-particles: 12, bath-temperature: {calibrated: bath-K12}}}
  boltzmann-K16: {seed: 2600, seeds: 3, sim: {<<: *flow, bath-particles: 16, bath-temperature: {calibrated: bath-K16}}}
  boltzmann-K24: {seed: 3400, seeds: 3, sim: {<<: *flow, bath-particles: 24, bath-temperature: {calibrated: bath-K24}}}

analyses:
  vortex-K1: {command: vortex, runs: [boltzmann-K1], options: *vortex}
  vortex-K2: {command: vortex, runs: [boltzmann-K2], options: *vortex}
  vortex-K4: {command: vortex, runs: [boltzmann-K4], options: *vortex}
  vortex-K8: {command: vortex, runs: [boltzmann-K8], options: *vortex}
  vortex-K12: {command: vortex, runs: [boltzmann-K12], options: *vortex}
  vortex-K16: {command: vortex, runs: [boltzmann-K16], options: *vortex}
  vortex-K24: {command: vortex, runs: [boltzmann-K24], options: *vortex}

report:
  kind: flow-sweep
  analyses: [vortex-K1, vortex-K2, vortex-K4, vortex-K8, vortex-K12, vortex-K16, vortex-K24]
  parameter: bath-particles
  reference: 0.008
  reference_label: paper, Boltzmann bath
