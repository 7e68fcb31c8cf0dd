# Tests of gran::analysis.
