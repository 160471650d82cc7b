find_package(benchmark REQUIRED)
pkg_check_modules(DYNAMICEDT3D REQUIRED IMPORTED_TARGET dynamicEDT3D)

# Benchmarks are built with the project but never run by ctest.
add_executable(esdf_bench esdf_bench.cc)
target_compile_options(esdf_bench PRIVATE ${EVA_WARNINGS})
target_compile_definitions(esdf_bench PRIVATE EVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(esdf_bench PRIVATE eva benchmark::benchmark PkgConfig::DYNAMICEDT3D
                                         PkgConfig::OCTOMAP)

add_executable(reference_bench reference_bench.cc)
target_compile_options(reference_bench PRIVATE ${EVA_WARNINGS})
target_link_libraries(reference_bench PRIVATE eva benchmark::benchmark)

add_executable(mpcc_bench mpcc_bench.cc)
target_compile_options(mpcc_bench PRIVATE ${EVA_WARNINGS})
target_link_libraries(mpcc_bench PRIVATE eva condensed_mpcc_reference)
target_include_directories(mpcc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/plan)

add_executable(flight_bench flight_bench.cc)
target_compile_options(flight_bench PRIVATE ${EVA_WARNINGS})
target_link_libraries(flight_bench PRIVATE eva)

add_executable(sensing_bench sensing_bench.cc)
target_compile_options(sensing_bench PRIVATE ${EVA_WARNINGS})
target_link_libraries(sensing_bench PRIVATE eva benchmark::benchmark)
