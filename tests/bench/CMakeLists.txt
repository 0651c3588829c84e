find_package(benchmark REQUIRED)
# Built by default, not run by CTest: ./build/tests/bench/contactfusion_bench
add_executable(contactfusion_bench fusion_bench.cpp allocation_counter.cpp)
target_link_libraries(contactfusion_bench PRIVATE contactfusion_fusion benchmark::benchmark)
target_compile_options(contactfusion_bench PRIVATE ${CONTACTFUSION_WARNINGS})

add_executable(contactfusion_scene_bench scene_bench.cpp)
target_link_libraries(contactfusion_scene_bench PRIVATE contactfusion_scene contactfusion_predictor benchmark::benchmark)
target_compile_options(contactfusion_scene_bench PRIVATE ${CONTACTFUSION_WARNINGS})
target_compile_definitions(contactfusion_scene_bench PRIVATE CONTACTFUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
