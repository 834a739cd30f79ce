teleop_add_benchmark(identify_bench SOURCES identify_bench.cpp LIBS teleop::identify_synthetic)
