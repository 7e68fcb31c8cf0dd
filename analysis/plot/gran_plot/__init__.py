"""Figure modules for gran-plot: each exposes main(argv) -> exit code."""
