# Google Benchmark programs (issue: speed and scale)
