# Elastic disks shrunk to seconds, for the test of analyses split into part jobs (split.sh):
# corr and structure over a state point of two seeds (--ensemble) and one of one seed, the same
# 12 frames each; vortex over 230 frames (its default origin frames, every 3rd, split into
# parts); a corr over files of different lengths, which cannot be split; a figure of a split
# analysis. Its numbers mean nothing.
study: tiny-split

x-run: &run {particles: 200, packing: 0.5, restitution: elastic, forcing: none, equilibrate: 10,
             frames: 12, frame-interval: 0.5}

runs:
  pair: {seed: 40, seeds: 2, sim: *run}
  single: {seed: 50, sim: {<<: *run, particles: 300}}
  long: {seed: 60, sim: {<<: *run, frames: 230, frame-interval: 0.1}}

analyses:
  corr: {command: corr, runs: [pair, single], options: [--blocks, 3]}
  structure: {command: structure, runs: [pair, single], options: [--blocks, 3]}
  vortex: {command: vortex, runs: [long], options: [--extent, 5, --bin, 1, --lag, 0.0, 0.5]}
  corr-mixed: {command: corr, runs: [single, long], options: [--blocks, 3]}
  collisions: {command: collisions, runs: [single]}

figures:
  corr-figure: {command: corr, results: [corr]}
