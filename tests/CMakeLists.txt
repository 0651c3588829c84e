if(CONTACTFUSION_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()

  # One test binary per module; each file tests one header.
  function(contactfusion_add_test_binary name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(${name} PRIVATE ${CONTACTFUSION_WARNINGS})
    target_compile_definitions(${name} PRIVATE
      CONTACTFUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CONTACTFUSION_ROBOTS_DIR="${CONTACTFUSION_ROBOTS_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endfunction()

  contactfusion_add_test_binary(fusion_tests
    fusion/voxel_key_test.cpp
    fusion/flat_key_map_test.cpp
    fusion/hypothesis_space_test.cpp
    fusion/likelihood_test.cpp
    fusion/integrator_test.cpp
    fusion/condenser_test.cpp
    fusion/space_export_test.cpp
    fusion/rejection_test.cpp
    fusion/models_path_test.cpp)
  target_link_libraries(fusion_tests PRIVATE contactfusion_fusion)

  contactfusion_add_test_binary(scene_tests
    scene/mesh_loader_test.cpp
    scene/urdf_loader_test.cpp
    scene/kinematics_test.cpp
    scene/collision_world_test.cpp
    scene/ray_caster_test.cpp
    scene/scene_mirror_test.cpp
    scene/sphere_model_test.cpp
    scene/object_sdf_test.cpp
    scene/simulated_world_test.cpp)
  target_link_libraries(scene_tests PRIVATE contactfusion_scene contactfusion_predictor nlohmann_json::nlohmann_json)

  contactfusion_add_test_binary(generators_tests
    generators/force_torque_generator_test.cpp
    generators/tactile_generator_test.cpp
    generators/finger_pose_generator_test.cpp
    generators/motion_support_generator_test.cpp
    generators/range_generator_test.cpp)
  target_link_libraries(generators_tests PRIVATE contactfusion_generators contactfusion_predictor)

  contactfusion_add_test_binary(predictor_tests
    predictor/fuse_config_test.cpp
    predictor/fuse_records_test.cpp
    predictor/fuse_command_test.cpp
    predictor/robot_config_yaml_test.cpp
    predictor/render_command_test.cpp
    predictor/generators_config_yaml_test.cpp
    predictor/scene_refiner_test.cpp
    predictor/null_regions_test.cpp
    predictor/simulation_predictor_test.cpp
    predictor/contact_attribution_test.cpp
    predictor/touch_episodes_test.cpp
    predictor/prediction_service_test.cpp
    predictor/replay_command_test.cpp
    predictor/validation_report_test.cpp
    predictor/validation_runner_test.cpp
    predictor/simulated_sensors_test.cpp)
  # zlib: validation_report_test decodes Chromium's PNG screenshots.
  find_package(ZLIB REQUIRED)
  target_link_libraries(predictor_tests PRIVATE contactfusion_predictor ZLIB::ZLIB)

  # Own binary: it replaces malloc to count allocations.
  contactfusion_add_test_binary(allocation_tests
    predictor/service_allocation_test.cpp
    bench/allocation_counter.cpp)
  target_link_libraries(allocation_tests PRIVATE contactfusion_predictor)

  # The command line as a user runs it, on the shipped example.
  add_test(NAME cli.fuse_example
    COMMAND contactfusion fuse ${PROJECT_SOURCE_DIR}/config/examples/two_contacts.jsonl
            --config ${PROJECT_SOURCE_DIR}/config/integrator.yaml --strict)
  set_tests_properties(cli.fuse_example PROPERTIES PASS_REGULAR_EXPRESSION "\"centroid\"")
  add_test(NAME cli.fuse_malformed_exits_2
    COMMAND sh -c "\"$1\" fuse \"$2\"; test $? -eq 2" sh $<TARGET_FILE:contactfusion>
            ${PROJECT_SOURCE_DIR}/tests/predictor/data/malformed.jsonl)
  add_test(NAME cli.replay_example
    COMMAND contactfusion replay ${PROJECT_SOURCE_DIR}/config/examples/readings.jsonl)
  set_tests_properties(cli.replay_example PROPERTIES PASS_REGULAR_EXPRESSION "\"link\":\"finger1_distal\"")
  add_test(NAME cli.inspect_builtin
    COMMAND contactfusion inspect ${PROJECT_SOURCE_DIR}/config/robots/builtin.yaml --joints joint2=0.5,joint4=1.2)
  set_tests_properties(cli.inspect_builtin PROPERTIES PASS_REGULAR_EXPRESSION "\"name\": \"finger3_distal\"")
  add_test(NAME cli.inspect_unknown_joint_exits_2
    COMMAND sh -c "\"$1\" inspect \"$2\" --joints elbow=1; test $? -eq 2" sh $<TARGET_FILE:contactfusion>
            ${PROJECT_SOURCE_DIR}/config/robots/builtin.yaml)
  set_tests_properties(cli.inspect_unknown_joint_exits_2 PROPERTIES PASS_REGULAR_EXPRESSION "unknown joint 'elbow'")
  set_tests_properties(cli.fuse_malformed_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "malformed.jsonl:3: hypotheses\\[0\\]\\.p: got")
endif()

if(CONTACTFUSION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
