/** @file The `tandem` executable: subcommand dispatch, and errors turned into exit codes. */

#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/facets_command.h"
#include "app/robot_commands.h"
#include "app/table_command.h"
#include "app/voice_routes.h"

namespace tandem::app {

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"serve", "start the workstation: HTTP API + operator page",
       "tandem serve [--scene FILE] [--port N (8080; 0 = any)] [--bind ADDR --allow-remote]\n"
       "             [--data-dir DIR] [--replay PCD|DIR] [--token T] [--web-root DIR]\n"
       "             [--width W --height H] [--seed N] [--egl-platform auto|device|surfaceless]\n"
       "             [--sim-speed X (1 = real time; 0 = as fast as physics runs)] [--no-robot]\n"
       "Prints 'Tandem ready: URL' (the URL carries the access token) and serves until\n"
       "SIGINT/SIGTERM. Listens on 127.0.0.1 unless --bind with --allow-remote is given.",
       RunServe},
      {"snapshot", "render one RGB-D snapshot of a scene to files",
       "tandem snapshot --out DIR [--scene FILE] [--no-noise] [--width W --height H | "
       "--prosilica]\n"
       "                [--replay PCD|DIR] [--pan RAD --tilt RAD] [--seed N]\n"
       "Writes color.png, depth.png (16-bit mm), depth_color.png, labels.png, labels16.png,\n"
       "cloud.pcd and snapshot.json into DIR and prints a JSON summary with timings.",
       RunSnapshot},
      {"robot", "load any URDF, print its joints and links, render it",
       "tandem robot URDF [--package-path DIR]... [--package NAME=DIR]... [--joint NAME=VALUE]...\n"
       "                  [--render PNG] [--width W --height H] [--strict]\n"
       "package://NAME/ URIs resolve through --package mappings, then folders named NAME in\n"
       "--package-path folders (and TANDEM_PACKAGE_PATH).\n"
       "--strict makes a missing mesh an error instead of a warning.",
       RunRobot},
      {"segment", "segment an object in a color (+ depth) image by rectangle and strokes",
       "tandem segment (--color IMG [--depth PNG_mm --intrinsics JSON] | --cloud PCD [--color "
       "IMG]\n"
       "                | --snapshot DIR)\n"
       "               --rect x,y,width,height [--strokes JSON] [--mode color|range|color+range]\n"
       "               --out MASK.png\n"
       "Graph cut on color and range (paper 000, sec. V). --strokes: a JSON list, possibly\n"
       "empty, of {\"label\": \"fg\"|\"bg\", \"radius_px\": R, \"points\": [[x, y], ...]}\n"
       "(pixel centers at integers). IMG: PNG, JPEG, BMP, TIFF or PPM, told by content.\n"
       "--cloud: an organized PCD (gives color and depth; --color then overrides its color).\n"
       "--snapshot: a folder `tandem snapshot` wrote. --mode defaults to color+range with\n"
       "depth, else color.\n"
       "Writes the mask (255 = object, 0 elsewhere) and prints a JSON summary with timings.\n"
       "Exit 1 when the rectangle leaves no background or a file is bad (message names it).",
       RunSegment},
      {"select", "segment an object, fit an object model to its points, print pose and grasps",
       "tandem select (--snapshot DIR | --color IMG --depth PNG_mm --intrinsics JSON | --cloud "
       "PCD)\n"
       "              (--rect x,y,width,height [--strokes JSON] [--mode M] | --mask MASK.png)\n"
       "              [--scene FILE | --models NAME|MESH,...] [--grasp-cache DIR] [--max-grasps "
       "N]\n"
       "              [--plan [--robot-pose x,y,z,yaw]]\n"
       "Segments as `tandem segment` does (or takes --mask, 255 = object), fits the models of\n"
       "the scene's objects (default scenes/default.json; or --models: built-in names or mesh\n"
       "files such as YCB textured.obj) by upright alignment + ICP and prints JSON: status\n"
       "(ok | no_fit), model, pose {xyz, quat_wxyz} of the model in the world, fitness,\n"
       "grasps [{pose, approach, width_m, score}] in the world, timings. World poses need\n"
       "the camera pose: --snapshot DIR (a `tandem snapshot` folder) or an intrinsics JSON\n"
       "with \"X_WC\" (snapshot.json works). Grasps are cached per mesh in --grasp-cache\n"
       "(default <temp>/tandem-grasps). Exit 0 for ok and no_fit; 1 for a bad file.\n"
       "--plan: the frame plans too (no simulator): a frame without a world (a PCD) is\n"
       "levelled on its dominant plane (z up, the plane at 0.60 m), the fit and the rest of\n"
       "the frame go into a world model (support, fitted object, occupied voxels), and the\n"
       "fixed arm (tandem_arm) plans a collision-free grasp of the fit against it; \"plan\"\n"
       "in the JSON. The arm stands behind the plane's edge nearest the camera, 0.55 m from\n"
       "the object and facing it, or at --robot-pose (m, rad; in the frame's world). Exit 1 when\n"
       "the frame has no plane or nothing fits.",
       RunSelect},
      {"pick", "pick and place a scene object in physics, print the outcome JSON", kPickUsage,
       RunPick},
      {"plan", "plan a joint-space path between two joint vectors of a URDF", kPlanUsage, RunPlan},
      {"experiment", "paper 000's select-fit-pick experiment in simulation (Fig. 6 tables)",
       kExperimentUsage, RunExperimentCommand},
      {"facets", "facets of an organized RGB-D frame (paper 001): images, labels, JSON",
       kFacetsUsage, RunFacetsCommand},
      {"grasp-trials", "paper 001's compliant-grasp repeatability experiment in simulation",
       kGraspTrialsUsage, RunGraspTrialsCommand},
      {"clear", "paper 001's clearing task in simulation: facets -> action until none left",
       kClearUsage, RunClearCommand},
      {"table", "table height, neck angle, objects and rows of one frame (paper 002)", kTableUsage,
       RunTableCommand},
      {"voice", "decode a spoken phrase against a table's command grammar (paper 002)", kVoiceUsage,
       RunVoiceCommand},
      {"fetch-back", "paper 002's fetch from the back row in physics, print the outcome JSON",
       kFetchBackUsage, RunFetchBackCommand},
      {"doro-experiment", "paper 002's experiment in simulation (Figs. 11-13 tables, SVG plots)",
       kDoroExperimentUsage, RunDoroExperimentCommand},
  };
  return kCommands;
}

namespace {

void PrintHelp() {
  std::printf(
      "tandem - shared-autonomy operator workstation\n\nusage: tandem <command> [options]\n\n");
  for (const auto& c : Commands()) std::printf("  %-12s %s\n", c.name, c.summary);
  std::printf(
      "\n'tandem <command> --help' shows a command's options.\n"
      "Exit codes: 0 success, 1 failure (message on stderr), 2 usage error.\n");
}

}  // namespace
}  // namespace tandem::app

int main(int argc, char** argv) {
  using namespace tandem::app;
  // Keep freed large blocks in the heap instead of returning them to the kernel: snapshots
  // allocate several MB each, and on these VMs every first-touched page costs ~10 us.
  // Benchmarks run under the same settings (tests/bench).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);

  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintHelp();
    return args.empty() ? kExitUsage : kExitOk;
  }
  const Command* command = nullptr;
  for (const auto& c : Commands()) {
    if (args[0] == c.name) command = &c;
  }
  if (command == nullptr) {
    std::fprintf(stderr, "tandem: unknown command '%s'\n\n", args[0].c_str());
    PrintHelp();
    return kExitUsage;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const auto& a : rest) {
    if (a == "--help" || a == "-h") {
      std::printf("%s\n\n%s\n", command->summary, command->usage);
      return kExitOk;
    }
  }
  try {
    return command->run(rest);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tandem %s: %s\n\nusage:\n%s\n", command->name, e.what(), command->usage);
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tandem %s: error: %s\n", command->name, e.what());
    return kExitFailure;
  }
}
