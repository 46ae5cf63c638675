//! OMPL's benchmark log format (`ompl::tools::Benchmark::saveResultsToStream`), which
//! `ompl_benchmark_statistics.py` and Planner Arena read.
