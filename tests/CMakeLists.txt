if(CONTACTFUSION_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()

  # One test binary per target, its files mirroring the target's folder; each file tests one
  # header. Tests find the built-in data through the binary's own ../share/contactfusion
  # (build/tests → build/share/contactfusion), exactly as the installed command does.
  # LOCK NAME: the binary's cases never run at the same time as others holding NAME (the
  # in-process server tests share one DDS domain and namespace).
  # SERIAL FILTER: the cases matching that gtest filter run with no other test beside them
  # (a real-time assertion that needs a core of its own).
  function(contactfusion_add_test_binary name)
    cmake_parse_arguments(arg "" "LOCK;SERIAL" "" ${ARGN})
    set(ARGN ${arg_UNPARSED_ARGUMENTS})
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(${name} PRIVATE ${CONTACTFUSION_WARNINGS})
    target_compile_definitions(${name} PRIVATE
      CONTACTFUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CONTACTFUSION_ROBOTS_DIR="${CONTACTFUSION_ROBOTS_DIR}")
    if(arg_SERIAL)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_SERIAL}" PROPERTIES RESOURCE_LOCK ${arg_LOCK})
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_SERIAL}" PROPERTIES RUN_SERIAL TRUE)
    elseif(arg_LOCK)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RESOURCE_LOCK ${arg_LOCK})
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
    endif()
  endfunction()

  contactfusion_add_test_binary(common_tests
    fusion/common/enum_names_test.cpp
    fusion/common/yaml_archive_test.cpp
    fusion/common/output_file_test.cpp
    fusion/common/utf8_test.cpp
    fusion/common/file_reader_test.cpp)
  target_link_libraries(common_tests PRIVATE contactfusion_common)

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

  # Scene tests load robots through io's robot config reader (tests may use any layer).
  contactfusion_add_test_binary(scene_tests
    scene/mesh_loader_test.cpp
    scene/png_writer_test.cpp
    scene/urdf_loader_test.cpp
    scene/kinematics_test.cpp
    scene/collision_world_test.cpp
    scene/ray_caster_test.cpp
    scene/scene_mirror_test.cpp
    scene/sphere_model_test.cpp
    scene/object_sdf_test.cpp
    scene/pose_refiner_test.cpp)
  target_link_libraries(scene_tests PRIVATE contactfusion_scene contactfusion_io nlohmann_json::nlohmann_json)

  contactfusion_add_test_binary(scene_sim_tests
    scene/sim/simulated_world_test.cpp)
  target_link_libraries(scene_sim_tests PRIVATE contactfusion_scene_sim contactfusion_io nlohmann_json::nlohmann_json)

  contactfusion_add_test_binary(generators_tests
    predictor/generators/force_torque_generator_test.cpp
    predictor/generators/tactile_generator_test.cpp
    predictor/generators/finger_pose_generator_test.cpp
    predictor/generators/motion_support_generator_test.cpp
    predictor/generators/range_generator_test.cpp
    predictor/generators/simulator_support_generator_test.cpp)
  target_link_libraries(generators_tests PRIVATE contactfusion_generators contactfusion_io)

  contactfusion_add_test_binary(prediction_tests
    predictor/prediction/null_regions_test.cpp
    predictor/prediction/contact_attribution_test.cpp
    predictor/prediction/surprise_detector_test.cpp
    predictor/prediction/surprise_hold_test.cpp
    predictor/prediction/force_apportioning_test.cpp
    predictor/prediction/touch_episodes_test.cpp
    predictor/prediction/contact_confidence_test.cpp
    predictor/prediction/depth_preparer_test.cpp
    predictor/prediction/prediction_service_test.cpp)
  target_link_libraries(prediction_tests PRIVATE contactfusion_prediction contactfusion_io contactfusion_cli)

  contactfusion_add_test_binary(grasp_tests
    predictor/grasp/grasp_controller_test.cpp)
  target_link_libraries(grasp_tests PRIVATE contactfusion_grasp)

  contactfusion_add_test_binary(io_tests
    predictor/io/fuse_config_test.cpp
    predictor/io/fuse_records_test.cpp
    predictor/io/readings_test.cpp
    predictor/io/service_config_yaml_test.cpp
    predictor/io/robot_config_yaml_test.cpp
    predictor/io/generators_config_yaml_test.cpp
    predictor/io/config_round_trip_test.cpp
    predictor/io/shipped_robots_test.cpp)
  target_link_libraries(io_tests PRIVATE contactfusion_io contactfusion_validation)

  # zlib: report_test decodes Chromium's PNG screenshots.
  find_package(ZLIB REQUIRED)
  contactfusion_add_test_binary(validation_tests
    predictor/validation/report_test.cpp
    predictor/validation/runner_test.cpp
    predictor/validation/sensor_models_test.cpp
    predictor/validation/touch_metrics_test.cpp
    predictor/validation/confidence_fit_test.cpp
    predictor/validation/surprise_experiment_test.cpp
    predictor/validation/refinement_audit_test.cpp
    predictor/validation/paired_difference_test.cpp
    predictor/validation/grasp_experiment_test.cpp)
  target_link_libraries(validation_tests PRIVATE contactfusion_validation ZLIB::ZLIB)

  contactfusion_add_test_binary(cli_tests
    predictor/cli/calibrate_ft_command_test.cpp
    predictor/cli/data_dir_test.cpp
    predictor/cli/progress_bar_test.cpp
    predictor/cli/fuse_command_test.cpp
    predictor/cli/inspect_command_test.cpp
    predictor/cli/render_command_test.cpp
    predictor/cli/replay_command_test.cpp
    predictor/cli/validate_command_test.cpp)
  target_link_libraries(cli_tests PRIVATE contactfusion_cli)

  contactfusion_add_test_binary(dds_tests
    predictor/dds/cdr_test.cpp
    predictor/dds/ros_names_test.cpp)
  target_link_libraries(dds_tests PRIVATE contactfusion_dds)

  contactfusion_add_test_binary(server_tests
    predictor/server/message_readings_test.cpp
    predictor/server/input_monitor_test.cpp
    predictor/server/input_reorder_test.cpp
    predictor/server/prediction_server_test.cpp
    predictor/server/security_test.cpp
    predictor/server/grasp_over_dds_test.cpp
    LOCK server_test_domain
    SERIAL *MalformedFlood*)
  target_link_libraries(server_tests PRIVATE contactfusion_server contactfusion_client contactfusion_validation)

  # The fuzz harnesses (tests/fuzz): one library for libFuzzer's binaries and for CTest's
  # replay of their corpora and regressions.
  add_library(contactfusion_fuzz_harnesses STATIC fuzz/text_harnesses.cpp fuzz/message_harnesses.cpp)
  target_include_directories(contactfusion_fuzz_harnesses PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(contactfusion_fuzz_harnesses PRIVATE ${CONTACTFUSION_WARNINGS})
  target_compile_definitions(contactfusion_fuzz_harnesses PUBLIC CONTACTFUSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(contactfusion_fuzz_harnesses PUBLIC contactfusion_io contactfusion_validation contactfusion_server)
  contactfusion_add_test_binary(fuzz_corpus_tests fuzz/corpus_replay_test.cpp)
  target_link_libraries(fuzz_corpus_tests PRIVATE contactfusion_fuzz_harnesses)
  add_executable(fuzz_make_seeds fuzz/make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE contactfusion_fuzz_harnesses)
  add_subdirectory(fuzz)

  # Own binary: it replaces malloc to count allocations — which a sanitizer's allocator does
  # too, so it is left out of sanitizer builds (scripts/check.sh).
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    message(STATUS "allocation_tests left out: a sanitizer replaces malloc (${CMAKE_CXX_FLAGS})")
  else()
    contactfusion_add_test_binary(allocation_tests
      predictor/prediction/service_allocation_test.cpp
      bench/allocation_counter.cpp)
    target_link_libraries(allocation_tests PRIVATE contactfusion_prediction contactfusion_io)
  endif()

  # The layers: no #include of a higher layer, and each folder includes only what its
  # target links (the table in scripts/check_layers.py, the same as the CMake link lines).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layout.include_layers
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(layout.include_layers PROPERTIES PASS_REGULAR_EXPRESSION "layers: ok")
  # The check itself: a tree with an include of a higher layer fails it.
  add_test(NAME layout.include_layers_catches_a_violation
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py --self-test)
  set_tests_properties(layout.include_layers_catches_a_violation PROPERTIES PASS_REGULAR_EXPRESSION "self-test: ok")
  # No header, comment or doc of the project points outside the repository.
  add_test(NAME layout.stands_alone
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR} --outside-references)
  set_tests_properties(layout.stands_alone PROPERTIES PASS_REGULAR_EXPRESSION "references: ok")

  # The command line as a user runs it, on the shipped example.
  set(cf $<TARGET_FILE:contactfusion>)
  add_test(NAME cli.fuse_example
    COMMAND contactfusion fuse ${PROJECT_SOURCE_DIR}/config/examples/two_contacts.jsonl --strict)
  set_tests_properties(cli.fuse_example PROPERTIES PASS_REGULAR_EXPRESSION "\"centroid\"")
  add_test(NAME cli.fuse_malformed_exits_2
    COMMAND sh -c "\"$1\" fuse \"$2\"; test $? -eq 2" sh ${cf}
            ${PROJECT_SOURCE_DIR}/tests/predictor/cli/data/malformed.jsonl)
  set_tests_properties(cli.fuse_malformed_exits_2 PROPERTIES
    PASS_REGULAR_EXPRESSION "malformed.jsonl:3: hypotheses\\[0\\]\\.p: got")
  add_test(NAME cli.replay_example
    COMMAND contactfusion replay ${PROJECT_SOURCE_DIR}/config/examples/readings.jsonl)
  set_tests_properties(cli.replay_example PROPERTIES PASS_REGULAR_EXPRESSION "\"link\":\"finger1_distal\"")
  # replay streams: cycles come out of a pipe while its input is still open.
  # (It waits for that cycle rather than killing replay after a fixed 7 s, which a sanitizer's
  # slower start exceeded.)
  add_test(NAME cli.replay_streams_in_a_pipe
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/predictor/cli/replay_pipe_test.py ${cf}
            ${PROJECT_SOURCE_DIR}/config/examples/readings.jsonl)
  set_tests_properties(cli.replay_streams_in_a_pipe PROPERTIES PASS_REGULAR_EXPRESSION "streamed" TIMEOUT 600)
  # A corpus of bad and extreme inputs across the commands: each a clear error naming what is
  # wrong, in time, no signal, no file touched that was not to be written.
  add_test(NAME cli.hostile_inputs
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/predictor/cli/hostile_inputs.py ${cf} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/hostile_inputs)
  set_tests_properties(cli.hostile_inputs PROPERTIES PASS_REGULAR_EXPRESSION "hostile inputs: ok" TIMEOUT 900)
  add_test(NAME cli.inspect_builtin
    COMMAND contactfusion inspect ${PROJECT_SOURCE_DIR}/config/robots/builtin.yaml --joints joint2=0.5,joint4=1.2)
  set_tests_properties(cli.inspect_builtin PROPERTIES PASS_REGULAR_EXPRESSION "\"name\": \"finger3_distal\"")
  # inspect tells what F/T compensation will use: the hand's mass and where it comes from.
  add_test(NAME cli.inspect_prints_the_hand_and_camera
    COMMAND contactfusion inspect ${PROJECT_SOURCE_DIR}/config/robots/builtin.yaml)
  set_tests_properties(cli.inspect_prints_the_hand_and_camera PROPERTIES
    PASS_REGULAR_EXPRESSION "\"hand_mass_from\": \"URDF inertials\"(.|\n)*\"fx\": 262.5")
  add_test(NAME cli.inspect_unknown_joint_exits_2
    COMMAND sh -c "\"$1\" inspect \"$2\" --joints elbow=1; test $? -eq 2" sh ${cf}
            ${PROJECT_SOURCE_DIR}/config/robots/builtin.yaml)
  set_tests_properties(cli.inspect_unknown_joint_exits_2 PROPERTIES PASS_REGULAR_EXPRESSION "unknown joint 'elbow'")
  # A progress bar only on a terminal: a redirected standard error gets no carriage returns.
  # The run's own exit status counts too (a sanitizer's report sets it).
  add_test(NAME cli.validate_no_progress_when_redirected
    COMMAND sh -c "\"$1\" validate --scenario \"$2\" --report \"$3\" 2>\"$3.stderr\" >/dev/null && test $(tr -dc '\\r' < \"$3.stderr\" | wc -c) -eq 0 && echo no-progress-bar || cat \"$3.stderr\""
            sh ${cf} ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/validation_reduced.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/validate_redirected)
  set_tests_properties(cli.validate_no_progress_when_redirected PROPERTIES PASS_REGULAR_EXPRESSION "no-progress-bar" COST 300)

  # Under a sanitizer the experiments' reduced runs (GraspExperimentTest, SurpriseExperimentTest,
  # ValidationRunner.ReducedScenario...) take 13-18 min each, so scripts/check.sh leaves them
  # out and the sanitizer build runs each experiment's command once, on its smallest scenario,
  # in their place: the experiment's code end to end on a fraction of the touches. Passed by exit
  # status alone, which a sanitizer's report sets. COST: the longest start first, so that a
  # fresh build's run does not end on one of them.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    add_test(NAME sanitizer.grasp_one_trial
      COMMAND contactfusion grasp --scenario ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/grasp_reduced.yaml
              --trials 1 --report ${CMAKE_CURRENT_BINARY_DIR}/grasp_one_trial --no-progress)
    set_tests_properties(sanitizer.grasp_one_trial PROPERTIES TIMEOUT 1200 COST 600)
    add_test(NAME sanitizer.surprise_one_touch_per_case
      COMMAND contactfusion surprise --scenario ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/surprise_one_touch.yaml
              --report ${CMAKE_CURRENT_BINARY_DIR}/surprise_one_touch --no-progress)
    set_tests_properties(sanitizer.surprise_one_touch_per_case PROPERTIES TIMEOUT 1200 COST 900)
  endif()

  # The server and the simulated robot as two processes over loopback DDS: the contacts
  # received equal, bit for bit, a replay of the server's own recording. Each DDS test has
  # its own domain, so tests running in parallel do not see each other.
  add_test(NAME server.serve_and_simrobot_match_replay
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/server/serve_simrobot_test.py ${cf}
            ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/validation_reduced.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/serve_simrobot 11)
  set_tests_properties(server.serve_and_simrobot_match_replay PROPERTIES PASS_REGULAR_EXPRESSION "serve/simrobot: ok" TIMEOUT 600)

  # Multi-robot sharing: robot A's server sees and shares, robot B's feels and fuses A's.
  add_test(NAME server.sharing_raises_the_other_robots_contacts
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/server/share_test.py ${cf}
            ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/validation_reduced.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/share 16)
  set_tests_properties(server.sharing_raises_the_other_robots_contacts PROPERTIES PASS_REGULAR_EXPRESSION "share test: ok" TIMEOUT 600)

  # Across hosts: the same two processes in two network namespaces joined by a veth pair
  # (skipped, with the reason, where namespaces cannot be made).
  add_test(NAME server.serve_and_simrobot_across_network_namespaces
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/server/netns_test.py ${cf}
            ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/validation_reduced.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/serve_simrobot_netns 15)
  set_tests_properties(server.serve_and_simrobot_across_network_namespaces PROPERTIES
    PASS_REGULAR_EXPRESSION "netns test: ok" SKIP_RETURN_CODE 77 TIMEOUT 600)

  # The example controller (config/examples/controller) built in the tree, beside the server
  # and the simulated robot: it stops at a confident contact.
  add_executable(example_controller ${PROJECT_SOURCE_DIR}/config/examples/controller/example_controller.cpp)
  target_link_libraries(example_controller PRIVATE contactfusion_client)
  target_compile_options(example_controller PRIVATE ${CONTACTFUSION_WARNINGS})
  add_test(NAME server.example_controller_stops_at_a_contact
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/server/example_controller_test.py ${cf} $<TARGET_FILE:example_controller>
            ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/validation_reduced.yaml 13)
  set_tests_properties(server.example_controller_stops_at_a_contact PROPERTIES PASS_REGULAR_EXPRESSION "example controller: ok" TIMEOUT 600)

  # Another vendor on the wire: a Fast DDS process reads contacts and diagnostics and
  # publishes a joint state the server accepts; its contacts equal the Cyclone client's.
  add_subdirectory(interop)
  add_test(NAME server.fastdds_peer_interoperates
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/interop/fastdds_interop_test.py ${cf} $<TARGET_FILE:fastdds_peer>
            ${PROJECT_SOURCE_DIR}/tests/predictor/validation/data/validation_reduced.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/fastdds_interop 12)
  set_tests_properties(server.fastdds_peer_interoperates PROPERTIES PASS_REGULAR_EXPRESSION "fastdds interop: ok" TIMEOUT 600)

  # Installed: the binary, libraries, headers, CMake package and data under a fresh prefix;
  # a downstream project fuses through the installed package; the installed command runs
  # from outside the clone.
  add_test(NAME install.downstream
    COMMAND sh ${PROJECT_SOURCE_DIR}/tests/downstream/run_install_test.sh ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/install_test ${CMAKE_COMMAND})
  set_tests_properties(install.downstream PROPERTIES PASS_REGULAR_EXPRESSION "install test: ok" TIMEOUT 600)
endif()

if(CONTACTFUSION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
