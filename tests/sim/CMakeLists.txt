# Tests of gran::sim.
