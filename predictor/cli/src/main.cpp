// The `contactfusion` command line: one subcommand per job.
#include <CLI/CLI.hpp>

#include <iostream>

#include "contactfusion/cli/calibrate_ft_command.hpp"
#include "contactfusion/cli/fuse_command.hpp"
#include "contactfusion/cli/progress_bar.hpp"
#include "contactfusion/cli/inspect_command.hpp"
#include "contactfusion/cli/render_command.hpp"
#include "contactfusion/cli/replay_command.hpp"
#include "contactfusion/cli/serve_command.hpp"
#include "contactfusion/cli/simrobot_command.hpp"
#include "contactfusion/cli/validate_command.hpp"
#include "contactfusion/cli/surprise_command.hpp"
#include "contactfusion/cli/grasp_command.hpp"
#include "contactfusion/common/log.hpp"

namespace {
int Run(int argc, char** argv);
}  // namespace

// Every command catches the errors it expects and names the file, line or option; anything
// else (a library's exception nobody foresaw) still ends with a message and exit 2, never an
// abort with a core dump.
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "contactfusion: unexpected error: " << e.what() << "\n";
    return 2;
  }
}

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"contactfusion: contact detection and localization by fusing contact hypotheses"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  contactfusion::predictor::FuseOptions fuse;
  CLI::App* fuse_cmd = app.add_subcommand("fuse", "Fuse recorded hypothesis batches (JSON Lines) into contacts");
  fuse_cmd->add_option("input", fuse.input, "JSON Lines input, or - for standard input")->required();
  fuse_cmd->add_option("--config", fuse.config, "YAML configuration (see config/integrator.yaml)");
  fuse_cmd->add_option("--output", fuse.output, "write the JSON document here instead of standard output");
  fuse_cmd->add_flag("--voxels", fuse.voxels, "also list each cycle's voxels");
  fuse_cmd->add_option("--octomap", fuse.octomap, "write the final space as OctoMap .bt (occupancy) or .ot (likelihood)");
  fuse_cmd->add_option("--ply", fuse.ply, "write the final space's evidenced voxels as PLY with likelihood");
  fuse_cmd->add_option("--set", fuse.overrides, "override a configuration key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  fuse_cmd->add_flag("--flush", fuse.flush, "emit a partial cycle at end of input");
  fuse_cmd->add_flag("--strict", fuse.strict, "an invalid hypothesis or batch is fatal (exit 2)");

  contactfusion::predictor::InspectOptions inspect;
  CLI::App* inspect_cmd = app.add_subcommand("inspect", "Print what a URDF or robot config loads to (JSON)");
  inspect_cmd->add_option("robot", inspect.robot, "ROBOT.urdf or ROBOT.yaml (config/robots/)")->required();
  inspect_cmd->add_option("--joints", inspect.joints, "joint positions: name=value,name=value (rad, m)");
  inspect_cmd->add_option("--package-path", inspect.package_paths, "a folder holding packages for package:// URIs");
  inspect_cmd->add_option("--allow-path", inspect.allowed_paths,
                          "a folder meshes may also come from (besides the URDF's folder and the package paths)");

  contactfusion::predictor::RenderOptions render;
  CLI::App* render_cmd = app.add_subcommand("render", "Draw the robot and objects to a PNG by ray casting (Bullet)");
  render_cmd->add_option("--robot", render.robot, "robot config or URDF (default: the built-in robot)");
  render_cmd->add_option("--objects", render.objects, "object list YAML (default: the built-in objects; none: no objects)");
  render_cmd->add_option("--joints", render.joints, "joint positions name=value,... (default: the built-in ready pose)");
  render_cmd->add_option("--output", render.output, "colour PNG; OUTPUT_ids.png and OUTPUT_ids.json are written beside it");
  render_cmd->add_option("--width", render.width, "pixels");
  render_cmd->add_option("--height", render.height, "pixels");
  render_cmd->add_option("--eye", render.eye, "camera position x y z (m)")->expected(3);
  render_cmd->add_option("--target", render.target, "point looked at x y z (m)")->expected(3);
  render_cmd->add_option("--fov", render.fov_deg, "vertical field of view (deg)");

  contactfusion::predictor::ReplayOptions replay;
  CLI::App* replay_cmd = app.add_subcommand("replay", "Run the prediction service over recorded raw readings (JSON Lines)");
  replay_cmd->add_option("input", replay.input, "readings (JSON Lines), or - for standard input")->required();
  replay_cmd->add_option("--config", replay.config, "service YAML (default: config/service.yaml)");
  replay_cmd->add_option("--output", replay.output, "write the JSON document here instead of standard output");
  replay_cmd->add_option("--record", replay.record, "also write the fused batches as fuse JSON Lines");
  replay_cmd->add_flag("--strict", replay.strict, "a sensor of the robot config that never sent a reading is an error (exit 3)");

  contactfusion::predictor::ValidateOptions validate;
  CLI::App* validate_cmd = app.add_subcommand("validate", "Run the validation experiment (paper Table I) on a simulated robot");
  validate_cmd->add_option("--scenario", validate.scenario, "scenario YAML (default: config/scenarios/builtin.yaml)");
  auto* seed_opt = validate_cmd->add_option("--seed", validate.seed, "the seed of the run (default 1)");
  validate_cmd->add_option("--seeds", validate.seeds, "A-B: every seed from A to B; the table is their median")->excludes(seed_opt);
  validate_cmd->add_option("--jobs", validate.jobs, "threads (default 2)");
  validate_cmd->add_option("--fit-confidence", validate.fit_confidence,
                           "fit the contacts' confidence model on this run (every contact kept) and write it to FILE.yaml");
  validate_cmd->add_option("--report", validate.report, "output folder for results.json, timing.json, report.html (default: validation-report)");
  bool no_progress = false;
  validate_cmd->add_flag("--no-progress", no_progress, "no progress bar (drawn only when standard error is a terminal)");

  contactfusion::predictor::SurpriseCommandOptions surprise;
  CLI::App* surprise_cmd = app.add_subcommand(
      "surprise", "Run the surprise and refinement experiment: the mirror wrong on purpose (an unknown, a missing, a moved object)");
  surprise_cmd->add_option("--scenario", surprise.common.scenario, "surprise scenario YAML (default: config/scenarios/surprise.yaml)");
  auto* surprise_seed = surprise_cmd->add_option("--seed", surprise.common.seed, "the seed of the run (default 1)");
  surprise_cmd->add_option("--seeds", surprise.common.seeds, "A-B: every seed from A to B; the figures pool them")->excludes(surprise_seed);
  surprise_cmd->add_option("--cases", surprise.cases, "NAME[,NAME...]: only these cases of the scenario (default: all)");
  surprise_cmd->add_option("--jobs", surprise.common.jobs, "threads (default 2)");
  surprise_cmd->add_option("--report", surprise.common.report, "output folder for results.json (default: surprise-report)");
  surprise_cmd->add_flag("--no-progress", no_progress, "no progress bar (drawn only when standard error is a terminal)");

  contactfusion::predictor::GraspCommandOptions grasp;
  CLI::App* grasp_cmd = app.add_subcommand(
      "grasp", "Run the grasping experiment: a bottle off where the robot believes it, grasped open loop and on contacts");
  grasp_cmd->add_option("--scenario", grasp.common.scenario, "grasp scenario YAML (default: config/scenarios/grasp_bottle.yaml)");
  auto* grasp_seed = grasp_cmd->add_option("--seed", grasp.common.seed, "the seed of the run (default 1)");
  grasp_cmd->add_option("--seeds", grasp.common.seeds, "A-B: every seed from A to B; the figures pool them")->excludes(grasp_seed);
  grasp_cmd->add_option("--trials", grasp.trials, "trials per seed (default: the scenario's, 50)");
  grasp_cmd->add_option("--jobs", grasp.common.jobs, "threads (default 2)");
  grasp_cmd->add_option("--report", grasp.common.report, "output folder for results.json, timing.json, report.html (default: grasp-report)");
  grasp_cmd->add_flag("--no-progress", no_progress, "no progress bar (drawn only when standard error is a terminal)");

  contactfusion::predictor::CalibrateFtOptions calibrate;
  CLI::App* calibrate_cmd = app.add_subcommand(
      "calibrate-ft", "Estimate the hand's mass and centre of mass behind the F/T sensor from still poses");
  calibrate_cmd->add_option("input", calibrate.input, "readings (JSON Lines: joint states and wrenches), or -")->required();
  calibrate_cmd->add_option("--robot", calibrate.robot, "robot config or URDF with the F/T sensor")->required();
  calibrate_cmd->add_option("--min-samples", calibrate.min_samples, "wrenches a pose must be held for (default 50)");
  calibrate_cmd->add_option("--still-tolerance", calibrate.still_tolerance, "joint motion within a still pose, rad or m (default 0.002)");

  contactfusion::server::ServerOptions serve;
  CLI::App* serve_cmd = app.add_subcommand("serve", "Run the prediction server on DDS topics (ROS 2 compatible) until Ctrl-C");
  serve_cmd->add_option("--config", serve.config, "service YAML (default: config/service.yaml)");
  serve_cmd->add_option("--namespace", serve.ns, "ROS namespace of every topic and service (default /)");
  serve_cmd->add_option("--domain", serve.domain, "DDS domain id (default: CYCLONEDDS_URI's, else 0)");
  serve_cmd->add_option("--security", serve.security_dir,
                        "DDS Security: a folder with identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, "
                        "governance.p7s, permissions.p7s (scripts/make_security.sh)");
  serve_cmd->add_option("--record", serve.record, "also record every reading delivered (the replay input format)");
  serve_cmd->add_option("--markers-rate", serve.markers_rate, "Hz of the RViz markers (default 10; 0: none)");
  serve_cmd->add_option("--frame", serve.frame_id, "the world frame's name in the headers (default world)");
  serve_cmd->add_option("--remap", serve.remaps, "FROM:=TO: read or write topic FROM (e.g. joint_states) as TO");
  serve_cmd->add_flag("--share", serve.share, "publish this server's hypothesis batches on hypotheses (multi-robot sharing)");
  serve_cmd->add_option("--share-from", serve.share_from,
                        "NS[=x,y,z,roll,pitch,yaw]: fuse that server's shared batches (its world in ours: m, degrees)");
  serve_cmd->add_option("--reorder-hold-ms", serve.reorder_hold_ms,
                        "longest a reading waits for a wrench stamped at or after it, so inputs reach the fusion in stamp "
                        "order across topics (default 50)")
      ->check(CLI::Range(0, 10000));
  bool depth_inline = false;
  serve_cmd->add_flag("--depth-inline", depth_inline, "prepare depth images on the fusion thread (they then delay the F/T cycles)");

  contactfusion::predictor::SimRobotOptions simrobot;
  CLI::App* simrobot_cmd = app.add_subcommand("simrobot", "Publish the validation world's robot live for a running server");
  simrobot_cmd->add_option("--scenario", simrobot.scenario, "scenario YAML (default: config/scenarios/builtin.yaml)");
  simrobot_cmd->add_option("--seed", simrobot.seed, "the seed (default 1)");
  simrobot_cmd->add_option("--touches", simrobot.touches, "only the first N touches (default: all)");
  simrobot_cmd->add_option("--namespace", simrobot.ns, "the server's namespace (default /)");
  simrobot_cmd->add_option("--domain", simrobot.domain, "DDS domain id (default: CYCLONEDDS_URI's, else 0)");
  simrobot_cmd->add_option("--security", simrobot.security_dir, "DDS Security folder of the robot's participant (as serve's)");
  simrobot_cmd->add_option("--remap", simrobot.remaps, "FROM:=TO, as the server's");
  simrobot_cmd->add_flag("--fast", simrobot.fast, "as fast as the server keeps up (each wrench waits for its cycle)");
  simrobot_cmd->add_option("--wait", simrobot.wait_s, "seconds to wait for the server (default 10)");
  simrobot_cmd->add_option("--output", simrobot.output, "write every cycle received here (JSON Lines)");
  simrobot_cmd->add_option("--jobs", simrobot.jobs, "threads simulating the touches first (default 2)");
  simrobot_cmd->add_flag("--latency", simrobot.latency, "measure each wrench's latency to its cycle's contacts (p50, p99, max)");
  simrobot_cmd->add_option("--latency-file", simrobot.latency_file, "with --latency: every cycle's 'stamp_ns latency_us', as received");
  simrobot_cmd->add_option("--repeat", simrobot.repeat, "publish the touches N times, stamps moved on each pass (default 1)");
  simrobot_cmd->add_option("--time-offset", simrobot.time_offset_s, "seconds added to every stamp (a robot restarted later)");
  simrobot_cmd->add_option("--duration", simrobot.duration_s, "stop after this many seconds of published stream (default: all touches)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  contactfusion::log().set_level(spdlog::level::from_str(log_level));

  if (*fuse_cmd) return contactfusion::predictor::RunFuse(fuse, std::cin, std::cout, std::cerr);
  if (*inspect_cmd) return contactfusion::predictor::RunInspect(inspect, std::cout, std::cerr);
  if (*render_cmd) return contactfusion::predictor::RunRender(render, std::cout, std::cerr);
  if (*calibrate_cmd) return contactfusion::predictor::RunCalibrateFt(calibrate, std::cin, std::cout, std::cerr);
  if (*serve_cmd) {
    serve.depth_thread = !depth_inline;
    return contactfusion::predictor::RunServe(serve, std::cout, std::cerr);
  }
  if (*simrobot_cmd) return contactfusion::predictor::RunSimRobot(simrobot, std::cout, std::cerr);
  if (*replay_cmd) return contactfusion::predictor::RunReplay(replay, std::cin, std::cout, std::cerr);
  if (*grasp_cmd) {
    grasp.common.progress = !no_progress && contactfusion::predictor::StderrIsTerminal();
    return contactfusion::predictor::RunGrasp(grasp, std::cout, std::cerr);
  }
  if (*surprise_cmd) {
    surprise.common.progress = !no_progress && contactfusion::predictor::StderrIsTerminal();
    return contactfusion::predictor::RunSurprise(surprise, std::cout, std::cerr);
  }
  if (*validate_cmd) {
    validate.progress = !no_progress && contactfusion::predictor::StderrIsTerminal();
    return contactfusion::predictor::RunValidate(validate, std::cout, std::cerr);
  }
  return 1;
}

}  // namespace
