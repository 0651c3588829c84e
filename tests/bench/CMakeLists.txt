find_package(benchmark REQUIRED)
# Built by default, not run by CTest: ./build/tests/bench/contactfusion_bench
add_executable(contactfusion_bench fusion_bench.cpp allocation_counter.cpp)
target_link_libraries(contactfusion_bench PRIVATE contactfusion_fusion benchmark::benchmark)
target_compile_options(contactfusion_bench PRIVATE ${CONTACTFUSION_WARNINGS})
