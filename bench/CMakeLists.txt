# Benchmarks: separate programs, never run by the test suite. `avatar-bench vdb` runs the vdb suite,
# `avatar-bench analysis` the analysis of a 53,939-grain station pair.
add_executable(avatar_bench avatar_bench.cpp vdb_bench.cpp analysis_bench.cpp imaging_bench.cpp
                           diagnose_hidden_bench.cpp diagnose_signatures_bench.cpp
                           diagnose_probe_bench.cpp diagnose_packing_bench.cpp)
set_target_properties(avatar_bench PROPERTIES OUTPUT_NAME avatar-bench)
target_link_libraries(avatar_bench PRIVATE avatar_diagnose avatar_imaging avatar_analysis avatar_dem avatar_vdb avatar_warnings)
