# Google Benchmark micro-benchmarks arrive with the speed work; `shakebox bench`
# measures whole steps.
