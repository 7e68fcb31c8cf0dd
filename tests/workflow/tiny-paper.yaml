# The paper's study shrunk to seconds (small boxes, few frames): every rule of the paper
# report, for the workflow's end-to-end test. Its numbers mean nothing.
study: tiny

x-common: &common {packing: 0.5, restitution: paper}
x-box: &box {<<: *common, forcing: white-noise, kick: {calibrated: kick}, initial-temperature: 30,
             equilibrate: 20, frames: 8, frame-interval: 0.5, collision-log: auto}
x-flow: &flow {<<: *common, particles: 400, initial-temperature: 1.05, equilibrate: 20, frames: 8,
               frame-interval: 1.0}
x-short: &short {<<: *common, particles: 200, initial-temperature: 1.05, equilibrate: 20, frames: 6,
                 frame-interval: 1}
x-vortex: &vortex [--extent, 6, --bin, 1, --lag, 0.0, 1.0]

calibrations:
  kick:
    {method: kick, target: 30, seed: 11, sim: {<<: *common, particles: 200, forcing: white-noise,
     target-temperature: 30, initial-temperature: 30, equilibrate: 20, frames: 2, frame-interval: 1}}
  acceleration:
    {method: search, option: acceleration, start: 1.0, target: 1.05, trials: 2, seed: 21,
     sim: {<<: *short, forcing: accelerated}}
  bath-temperature:
    {method: search, option: bath-temperature, start: 1.5, target: 1.05, trials: 2, seed: 22,
     sim: {<<: *short, forcing: boltzmann}}

runs:
  box-a: {seed: 100, sim: {<<: *box, particles: 200}}
  box-b: {seed: 101, sim: {<<: *box, particles: 400}}
  box-c: {seed: 102, sim: {<<: *box, particles: 800}}
  flow-white-noise: {seed: 201, sim: {<<: *flow, forcing: white-noise, target-temperature: 1.05}}
  flow-accelerated: {seed: 202, sim: {<<: *flow, forcing: accelerated, acceleration: {calibrated: acceleration}}}
  flow-boltzmann: {seed: 203, sim: {<<: *flow, forcing: boltzmann, bath-temperature: {calibrated: bath-temperature}}}
  flow-elastic: {seed: 204, sim: {<<: *flow, restitution: elastic, forcing: none}}
  elastic-check: {seed: 301, sim: {<<: *common, particles: 200, restitution: elastic, forcing: none,
                                   equilibrate: 20, frames: 20, frame-interval: 1}}

x-boxes: &boxes [box-a, box-b, box-c]
analyses:
  corr: {command: corr, runs: *boxes}
  collisions: {command: collisions, runs: *boxes}
  pressure: {command: pressure, runs: *boxes, options: [--skip, 0, --blocks, 4, --fit, --fit-range, all, --l0, 10]}
  elastic-pressure: {command: pressure, runs: [elastic-check], options: [--skip, 0, --blocks, 4]}
  structure: {command: structure, runs: *boxes, options: [--blocks, 4]}
  currents: {command: currents, runs: *boxes, options: [--blocks, 4, --max-lag, 2]}
  vortex-white-noise: {command: vortex, runs: [flow-white-noise], options: *vortex}
  vortex-accelerated: {command: vortex, runs: [flow-accelerated], options: *vortex}
  vortex-boltzmann: {command: vortex, runs: [flow-boltzmann], options: *vortex}
  vortex-elastic: {command: vortex, runs: [flow-elastic], options: *vortex}
  snapshot-white-noise: {command: snapshot, runs: [flow-white-noise], options: [--frame, -1]}

figures:
  fig1: {command: corr, results: [corr]}
  fig2: {command: pressure, results: [pressure]}
  fig4:
    command: vortex
    results: [vortex-white-noise, vortex-accelerated, vortex-boltzmann, vortex-elastic]
    options: [--labels, white-noise, accelerated, boltzmann, elastic]
  fig7: {command: structure, results: [structure]}

report: {kind: paper, kick: kick, structure_fit_k_max: 3.0}
