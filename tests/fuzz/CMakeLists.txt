# Fuzz targets for every parser. With EVA_FUZZ=ON (clang, scripts/fuzz.sh)
# each is a libFuzzer binary fuzz_NAME; otherwise each is a replay program
# fuzz_NAME_replay that ctest runs over the seed corpus and the inputs that
# once crashed (regressions/NAME), so a fixed crash stays fixed.
set(EVA_FUZZ_SOURCE_pcd fuzz_pcd.cc)
set(EVA_FUZZ_SOURCE_octomap fuzz_octomap.cc)
set(EVA_FUZZ_SOURCE_mesh fuzz_mesh.cc)
set(EVA_FUZZ_SOURCE_yaml fuzz_yaml.cc)
# One target per format of the log-format table (lib/log/log_format_table.cc):
# target name and format name.
set(EVA_LOG_FUZZ_FORMATS eva_csv:csv tum:tum euroc:euroc rosbag:bag ulog:ulog mcap:mcap
                         sqlite_bag:bag2 motive:motive rostopic:rostopic)
set(EVA_FUZZ_TARGETS pcd octomap mesh yaml cdr)
foreach(pair ${EVA_LOG_FUZZ_FORMATS})
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 target)
  list(GET parts 1 format)
  set(EVA_FUZZ_SOURCE_${target} fuzz_trajectory.cc)
  set(EVA_FUZZ_DEFINES_${target} EVA_FUZZ_FORMAT="${format}")
  list(APPEND EVA_FUZZ_TARGETS ${target})
endforeach()
set(EVA_FUZZ_SOURCE_cdr fuzz_cdr.cc)

foreach(target ${EVA_FUZZ_TARGETS})
  if(EVA_FUZZ)
    set(exe fuzz_${target})
    add_executable(${exe} ${EVA_FUZZ_SOURCE_${target}})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_${target}_replay)
    add_executable(${exe} ${EVA_FUZZ_SOURCE_${target}} replay_main.cc)
    add_test(NAME ${exe} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                                        ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    set_tests_properties(${exe} PROPERTIES LABELS unit)
  endif()
  target_compile_definitions(${exe} PRIVATE ${EVA_FUZZ_DEFINES_${target}})
  target_compile_options(${exe} PRIVATE ${EVA_WARNINGS})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/lib/log)
  target_link_libraries(${exe} PRIVATE eva)
endforeach()
