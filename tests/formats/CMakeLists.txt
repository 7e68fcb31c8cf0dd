# Tests of gran::formats.
