// dualhex-render: offscreen video of a dual-frame hexacopter scenario (OSMesa + MuJoCo).
//   dualhex-render SCENARIO.xml -o FLIGHT.mp4 [--width W --height H --fps F --preset fast|high]
//                  [--camera chase|fixed|top|side|NAME] [--start S --duration D]
//                  [--vehicle nominal|imperfect] [--out-dir DIR] [--no-thrust-arrows]
//   dualhex-render SCENARIO.xml --frames DIR ...     (PNG stills instead of a video)
//   dualhex-render SCENARIO.xml --still T -o X.png   (one frame at time T)
// The flight is dualhex-sim's, through runner::run_scenario (same physics, controller and
// trace; --out-dir writes the same trace.csv and summary.json). Frames are paced by
// simulated time: frame k shows t = start + k / fps. apps/render/README.md has the details.
// Exit codes: 0 rendered (the flight verdict is printed, pass or fail), 1 rendering failed
// or was interrupted (no video file is left behind), 2 bad input, missing ffmpeg or
// unwritable output (nothing is written).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_exit.h"
#include <mujoco/mujoco.h>

#include "runner/mujoco_errors.h"
#include "render/flight_renderer.h"
#include "render/image_output.h"
#include "render/progress.h"
#include "runner/atomic_file.h"
#include "runner/run.h"
#include "runner/temp_dir.h"
#include "runner/scenario.h"

namespace {

namespace fs = std::filesystem;
using dualhex::runner::Scenario;
using dualhex::runner::VehicleVariant;

using dualhex::apps::kExitBadInput;
constexpr int kExitOk = dualhex::apps::kExitPass, kExitRenderFailed = dualhex::apps::kExitFail;
// Image size limits, enforced by --width/--height and shown by --help. 8192 works with
// OSMesa (8192x16 and 16x8192 render); video also needs even sizes (yuv420p), PNG does not.
constexpr int kMinSize = 16, kMaxSize = 8192;

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A dead ffmpeg must show up as a failed write, not kill us before we clean up.
  std::signal(SIGPIPE, SIG_IGN);
}

struct Interrupted {};
struct RenderFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

int bad_input(const std::string& msg) {
  std::cerr << "dualhex-render: error: " << msg << "\n";
  return kExitBadInput;
}

bool ends_with_png(const std::string& p) {
  std::string ext = fs::path(p).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dualhex-render: offscreen video of a dual-frame hexacopter scenario (MuJoCo 4, OSMesa, ffmpeg).\n"
      "The flight is exactly dualhex-sim's; frames are paced by simulated time (frame k at start + k/fps).\n"
      "Exit codes: 0 rendered (the flight verdict is printed), 1 rendering failed or interrupted,\n"
      "2 bad input, ffmpeg missing or output not writable."};

  std::string scenario_path, output, frames_dir, out_dir, vehicle, preset = "fast", camera = "chase";
  int width = 1280, height = 720;
  double fps = 30.0, start = 0.0, duration = -1.0, still = -1.0;
  bool no_thrust_arrows = false;
  app.add_option("scenario", scenario_path, "Scenario file (scenarios/README.md)")->required();
  CLI::Option* o_out = app.add_option("-o,--output", output,
                                      "Video file (H.264 MP4 via ffmpeg), or the PNG file with --still");
  CLI::Option* o_frames =
      app.add_option("--frames", frames_dir, "Write PNG stills DIR/frame_00000.png ... instead of a video");
  app.add_option("--width", width, "Image width in pixels; must be even for video (yuv420p), may be odd for PNG")
      ->capture_default_str()->check(CLI::Range(kMinSize, kMaxSize));
  app.add_option("--height", height, "Image height in pixels; must be even for video (yuv420p), may be odd for PNG")
      ->capture_default_str()->check(CLI::Range(kMinSize, kMaxSize));
  app.add_option("--fps", fps, "Frames per second of simulated time")->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--preset", preset,
                 "fast: 1024 shadow map, no MSAA, no reflections; high: 4096 shadow map, 4x MSAA, reflections")
      ->capture_default_str()->check(CLI::IsMember({"fast", "high"}));
  app.add_option("--camera", camera,
                 "chase (follows the vehicle), fixed (looks at the reference path's centre), top, side, "
                 "or the name of any camera in the model")
      ->capture_default_str();
  CLI::Option* o_start = app.add_option("--start", start, "Start of the rendered window, simulated s "
                                                          "(the physics always runs from t = 0)")
                             ->capture_default_str()->check(CLI::NonNegativeNumber);
  CLI::Option* o_duration =
      app.add_option("--duration", duration, "Length of the rendered window, simulated s (default: to the end)")
          ->check(CLI::PositiveNumber);
  CLI::Option* o_still = app.add_option("--still", still, "Render one frame at simulated time T into -o X.png")
                             ->check(CLI::NonNegativeNumber);
  app.add_option("--vehicle", vehicle, "nominal or imperfect (overrides the scenario's <vehicle variant>)")
      ->check(CLI::IsMember({"nominal", "imperfect"}));
  app.add_option("--out-dir", out_dir,
                 "Also keep trace.csv and summary.json of the run in DIR (identical to dualhex-sim run)");
  app.add_flag("--no-thrust-arrows", no_thrust_arrows,
               "Hide the thrust arrows (drawn by the vehicle plugin, 0.05 m per N; hidden by turning off "
               "the rotors' actuator group)");
  o_frames->excludes(o_out);
  o_still->excludes(o_frames)->excludes(o_start)->excludes(o_duration);

  if (const std::optional<int> rc = dualhex::apps::parse_or_exit(app, argc, argv)) return *rc;

  enum class Mode { kVideo, kFrames, kStill } mode;
  if (*o_still) {
    if (output.empty()) return bad_input("--still needs -o X.png");
    if (!ends_with_png(output)) return bad_input("--still writes a PNG: give -o a .png file (got " + output + ")");
    mode = Mode::kStill;
  } else if (*o_frames) {
    mode = Mode::kFrames;
  } else {
    if (output.empty()) return bad_input("give -o FLIGHT.mp4, --frames DIR or --still T -o X.png");
    if (ends_with_png(output)) return bad_input("-o " + output + ": for PNG output use --still T or --frames DIR");
    mode = Mode::kVideo;
  }

  // Everything that can be checked before the flight is checked first: no output then.
  std::string ffmpeg, error;
  if (mode == Mode::kVideo) {
    ffmpeg = dualhex::render::find_in_path("ffmpeg");
    if (ffmpeg.empty())
      return bad_input("ffmpeg not found in PATH (install it: apt-get install ffmpeg), or render PNG stills "
                       "with --frames DIR");
    if (width % 2 || height % 2)
      return bad_input((width % 2 ? "--width " + std::to_string(width) : "--height " + std::to_string(height)) +
                       ": must be even for video (H.264 yuv420p); odd sizes are only for PNG (--still, --frames)");
  }
  if (mode != Mode::kFrames && !dualhex::render::can_create_file(output, &error)) return bad_input("-o " + error);

  Scenario sc;
  if (!dualhex::runner::load_scenario(scenario_path, &sc, &error)) return bad_input(error);
  VehicleVariant variant = sc.variant;
  if (vehicle == "imperfect") variant = VehicleVariant::kImperfect;
  if (vehicle == "nominal") variant = VehicleVariant::kNominal;

  long total_frames = 1;
  if (mode == Mode::kStill) {
    if (still > sc.duration_s + 1e-9)
      return bad_input("--still " + std::to_string(still) + ": after the end of the scenario (" +
                       std::to_string(sc.duration_s) + " s)");
    start = still;
  } else {
    if (start >= sc.duration_s)
      return bad_input("--start " + std::to_string(start) + ": at or after the end of the scenario (" +
                       std::to_string(sc.duration_s) + " s)");
    if (duration < 0.0) duration = sc.duration_s - start;
    if (start + duration > sc.duration_s + 1e-9)
      return bad_input("--start + --duration = " + std::to_string(start + duration) +
                       " s: beyond the end of the scenario (" + std::to_string(sc.duration_s) + " s)");
    total_frames = std::max(1L, static_cast<long>(std::floor(duration * fps + 1e-9)));
  }

  // The camera name is checked against the model before flying.
  dualhex::runner::install_error_handlers();
  {
    char buf[1000] = "";
    mjModel* m = nullptr;
    try {
      m = mj_loadXML(sc.model_path.c_str(), nullptr, buf, sizeof(buf));
    } catch (const std::exception& e) {
      return bad_input(sc.model_path + ": " + e.what());
    }
    if (!m) return bad_input(sc.model_path + ": cannot load model: " + buf);
    const bool ok = dualhex::render::camera_available(m, camera, &error);
    mj_deleteModel(m);
    if (!ok) return bad_input(error);
  }
  // These create the folders, so they come after every other check (nothing is made on exit 2).
  if (mode == Mode::kFrames && !dualhex::runner::prepare_output_dir(frames_dir, &error))
    return bad_input("--frames " + error);
  if (!out_dir.empty() && !dualhex::runner::prepare_output_dir(out_dir, &error)) return bad_input("--out-dir " + error);

  // run_scenario always writes trace.csv and summary.json; without --out-dir they go to a
  // private temporary folder, removed at exit.
  dualhex::runner::TempDir tmp;
  if (out_dir.empty()) {
    if (!tmp.make("render", &error)) return bad_input(error);
    out_dir = tmp.path();
  }

  dualhex::render::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.preset = preset == "high" ? dualhex::render::Preset::kHigh : dualhex::render::Preset::kFast;
  settings.camera = camera;
  settings.thrust_arrows = !no_thrust_arrows;

  dualhex::render::VideoEncoder encoder;
  if (mode == Mode::kVideo && !encoder.open(ffmpeg, output, width, height, fps, &error)) {
    std::cerr << "dualhex-render: error: " << error << "\n";
    return kExitRenderFailed;
  }

  install_signal_handlers();
  std::unique_ptr<dualhex::render::FlightRenderer> renderer;
  std::vector<unsigned char> rgb;
  dualhex::render::Progress progress(total_frames, stderr);
  long next = 0;
  const auto frame_time = [&](long k) { return start + static_cast<double>(k) / fps; };
  char name[64];

  const dualhex::runner::StepObserver observer = [&](dualhex::runner::Simulation& sim) {
    if (g_stop_signal) throw Interrupted{};
    if (!renderer) {
      std::string why;
      renderer = dualhex::render::FlightRenderer::create(sim, settings, &why);
      if (!renderer) throw RenderFailure("cannot set up rendering: " + why);
    }
    renderer->observe_step(sim);
    // Frame k is drawn at the step nearest to its time (within half a step).
    const double half_step = 0.5 * sim.model()->opt.timestep;
    while (next < total_frames && sim.time() + half_step >= frame_time(next)) {
      renderer->render(sim, &rgb);
      std::string why;
      if (mode == Mode::kVideo) {
        if (!encoder.write(rgb, &why)) throw RenderFailure(why);
      } else {
        std::string path = output;
        if (mode == Mode::kFrames) {
          std::snprintf(name, sizeof(name), "frame_%05ld.png", next);
          path = (fs::path(frames_dir) / name).string();
        }
        if (!dualhex::render::write_png(path, width, height, rgb, &why)) throw RenderFailure(why);
      }
      ++next;
      progress.update(next);
    }
  };

  dualhex::runner::RunResult result;
  try {
    if (!dualhex::runner::run_scenario(sc, variant, out_dir, &result, &error, observer))
      return bad_input(error);
  } catch (const Interrupted&) {
    progress.finish();
    std::cerr << "dualhex-render: interrupted by signal " << static_cast<int>(g_stop_signal)
              << "; no output written\n";
    return kExitRenderFailed;
  } catch (const RenderFailure& e) {
    progress.finish();
    std::cerr << "dualhex-render: error: " << e.what() << "\n";
    return kExitRenderFailed;
  } catch (const std::exception& e) {
    progress.finish();
    std::cerr << "dualhex-render: error: " << e.what() << "\n";
    return kExitRenderFailed;
  }
  progress.finish();
  const double render_fps = progress.frames_per_second();

  if (next == 0) {
    std::cerr << "dualhex-render: error: no frame rendered"
              << (result.diverged ? " (the flight diverged before the requested time)" : "") << "\n";
    return kExitRenderFailed;
  }
  if (next < total_frames)
    std::cerr << "dualhex-render: warning: the flight ended before the window did; " << next << " of "
              << total_frames << " frames rendered\n";
  if (mode == Mode::kVideo && !encoder.finish(&error)) {
    std::cerr << "dualhex-render: error: " << error << "\n";
    return kExitRenderFailed;
  }

  std::printf("%s\n", result.verdict.c_str());
  const std::string where = mode == Mode::kFrames ? frames_dir + "/frame_*.png" : output;
  std::printf("rendered %ld frame%s %dx%d (%s, camera %s) at %.1f frames/s: %s\n", next, next == 1 ? "" : "s",
              width, height, preset.c_str(), camera.c_str(), render_fps, where.c_str());
  if (tmp.path().empty()) std::printf("outputs: %s/trace.csv %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
  return kExitOk;
}
