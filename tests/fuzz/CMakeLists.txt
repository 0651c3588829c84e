# libFuzzer binaries, one per harness (scripts/fuzz.sh builds them with clang and
# -fsanitize=fuzzer-no-link,address,undefined on everything).
option(CONTACTFUSION_BUILD_FUZZERS "Build the libFuzzer binaries (clang only)" OFF)
if(CONTACTFUSION_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CONTACTFUSION_BUILD_FUZZERS needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(CONTACTFUSION_FUZZ_TARGETS fuse_record reading fuse_config generators_config confidence_config
      scene_objects scenario service_config robot_config urdf png server_messages)
  add_custom_target(contactfusion_fuzzers)
  foreach(target IN LISTS CONTACTFUSION_FUZZ_TARGETS)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE CONTACTFUSION_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE contactfusion_fuzz_harnesses)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(contactfusion_fuzzers fuzz_${target})
  endforeach()
endif()
