// dualhex-render end to end, as a user runs it (paths from CMake: DUALHEX_RENDER_BIN,
// DUALHEX_SIM_BIN), on scenarios/paper_circle.xml:
//   - an MP4 of 2 s at 320x240, 25 fps: ffprobe says h264, 320x240, exactly 50 frames; the
//     decoded frames are pictures (not blank) and the last differs from the first;
//   - --still T -o X.png: a PNG of the requested size (odd sizes too, and the maximum);
//   - PNG stills with --frames, paced by simulated time;
//   - the render run's trace.csv equals dualhex-sim's;
//   - missing ffmpeg, unwritable output, bad sizes: exit 2, a message naming the option or
//     path, and no output file.
// Every invocation flies the whole 30 s scenario (the physics always runs from t = 0 to the
// end, ~1.5 s here), so the test runs each render once and checks all it can on it.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#define STB_IMAGE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#ifndef DUALHEX_RENDER_BIN
#error "DUALHEX_RENDER_BIN must be the path of dualhex-render (tests/CMakeLists.txt)"
#endif
#ifndef DUALHEX_SIM_BIN
#error "DUALHEX_SIM_BIN must be the path of dualhex-sim (tests/CMakeLists.txt)"
#endif

namespace {

namespace fs = std::filesystem;

const std::string kScenario = std::string(DUALHEX_SOURCE_DIR) + "/scenarios/paper_circle.xml";

// Known-answer floors for "the picture is not blank" and "the picture changed".
// Variance of the luma (0..255) over a frame: a blank or single-colour frame is ~0 (H.264
// noise adds well under 1); the paper-circle frames at 320x240 measure 3300 and more (sky
// gradient, checkered floor, vehicle, HUD). 100 (a spread of 10 grey levels) is far from both.
constexpr double kMinLumaVariance = 100.0;
// A pixel "changed" when a channel moved by more than 24 of 255 (H.264 at crf 20 moves
// static pixels by a few levels, never this much). Between frame 0 (t = 0) and frame 49
// (t = 1.96 s) the vehicle climbs away from the floor, so the chase camera's view of the
// floor shifts, and the HUD's digits change: measured 44 % of the pixels. 5 % is a floor a
// frozen video (~0 %, or only the HUD's time digits, ~1 %) cannot reach.
constexpr int kChangedLevel = 24;
constexpr double kMinChangedFraction = 0.05;

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // rows top to bottom
};

double luma_variance(const unsigned char* rgb, size_t pixels) {
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < pixels; ++i) {
    const double y = 0.299 * rgb[3 * i] + 0.587 * rgb[3 * i + 1] + 0.114 * rgb[3 * i + 2];
    sum += y;
    sum2 += y * y;
  }
  const double mean = sum / static_cast<double>(pixels);
  return sum2 / static_cast<double>(pixels) - mean * mean;
}

double changed_fraction(const unsigned char* a, const unsigned char* b, size_t pixels) {
  size_t changed = 0;
  for (size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < 3; ++c)
      if (std::abs(int(a[3 * i + c]) - int(b[3 * i + c])) > kChangedLevel) {
        ++changed;
        break;
      }
  return static_cast<double>(changed) / static_cast<double>(pixels);
}

// Width and height from a PNG's header: the 8-byte signature, then the IHDR chunk (length,
// "IHDR", width and height as big-endian 32-bit integers). False if it is not a PNG.
bool png_size(const fs::path& p, int* width, int* height) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof(h))) return false;
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSig, kSig + 8, h) || std::string(reinterpret_cast<char*>(h + 12), 4) != "IHDR") return false;
  const auto be32 = [](const unsigned char* b) {
    return static_cast<int>(uint32_t(b[0]) << 24 | uint32_t(b[1]) << 16 | uint32_t(b[2]) << 8 | uint32_t(b[3]));
  };
  *width = be32(h + 16);
  *height = be32(h + 20);
  return true;
}

bool load_png(const fs::path& p, Image* img) {
  int n = 0;
  unsigned char* data = stbi_load(p.string().c_str(), &img->width, &img->height, &n, 3);
  if (!data) return false;
  img->rgb.assign(data, data + static_cast<size_t>(img->width) * img->height * 3);
  stbi_image_free(data);
  return true;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "dualhex_render_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    root_ = tmpl;
    dir_ = root_ / "out";  // outputs only: the tests check what is (not) left in it
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(root_, ec);
  }

  // Runs a shell command line; returns its exit status (-1 if it did not exit normally) and
  // keeps its stderr in stderr_ (stdout is discarded).
  int run(const std::string& cmd) {
    const fs::path err = root_ / "stderr.txt";
    const int status = std::system(("{ " + cmd + "; } >/dev/null 2>'" + err.string() + "'").c_str());
    stderr_ = read_all(err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::string render_cmd(const std::string& args, int width = 160, int height = 120) {
    return std::string("'") + DUALHEX_RENDER_BIN + "' '" + kScenario + "' --width " + std::to_string(width) +
           " --height " + std::to_string(height) + " " + args;
  }
  static std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  static bool have(const std::string& program) {
    return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
  }
  std::vector<std::string> dir_entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }
  // Exit 2, a message naming `names` (the option or the path), nothing written in dir_.
  void expect_bad_input(const std::string& cmd, const std::string& names, const std::string& why) {
    SCOPED_TRACE(why + ": " + cmd);
    EXPECT_EQ(run(cmd), 2) << stderr_;
    EXPECT_NE(stderr_.find(names), std::string::npos) << "the message does not name " << names << ": " << stderr_;
    EXPECT_TRUE(dir_entries().empty()) << "left in the output folder: " << dir_entries().front();
  }

  fs::path root_, dir_;
  std::string stderr_;
};

// 2 s at 320x240, 25 fps: ffprobe reports h264, 320x240 and exactly 50 frames (frame count
// = floor(duration * fps), frame k at t = k/25); only the final file is left; decoded to
// RGB, every frame is a picture and the last differs from the first.
TEST_F(RenderTest, VideoIsH264WithFiftyChangingFrames) {
  if (!have("ffmpeg")) FAIL() << "ffmpeg not installed (scripts/setup.sh installs it)";
  ASSERT_TRUE(have("ffprobe")) << "ffmpeg is installed without ffprobe (Debian's ffmpeg package has both)";
  constexpr int kW = 320, kH = 240, kFrames = 50;
  const fs::path mp4 = dir_ / "flight.mp4";
  ASSERT_EQ(run(render_cmd("--fps 25 --start 0 --duration 2 -o '" + mp4.string() + "'", kW, kH)), 0) << stderr_;
  ASSERT_EQ(dir_entries(), std::vector<std::string>{"flight.mp4"}) << "a temporary file was left next to the video";

  const fs::path probe = root_ / "probe.txt";
  ASSERT_EQ(run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" + mp4.string() + "' > '" +
                probe.string() + "'"),
            0)
      << stderr_;
  std::string out = read_all(probe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  EXPECT_EQ(out, "h264,320,240,50");

  // Decode every frame to raw RGB through a pipe.
  const std::string cmd = "ffmpeg -v error -i '" + mp4.string() + "' -f rawvideo -pix_fmt rgb24 -";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::vector<unsigned char> raw;
  unsigned char buf[1 << 16];
  for (size_t n; (n = std::fread(buf, 1, sizeof(buf), pipe)) > 0;) raw.insert(raw.end(), buf, buf + n);
  ASSERT_EQ(pclose(pipe), 0) << "ffmpeg could not decode " << mp4;
  const size_t pixels = static_cast<size_t>(kW) * kH, frame_bytes = pixels * 3;
  ASSERT_EQ(raw.size(), frame_bytes * kFrames) << "decoded bytes are not 50 frames of 320x240 RGB";
  double min_variance = 1e30;
  for (int k = 0; k < kFrames; ++k) {
    const double v = luma_variance(raw.data() + frame_bytes * k, pixels);
    min_variance = std::min(min_variance, v);
    EXPECT_GT(v, kMinLumaVariance) << "frame " << k << " is blank";
  }
  const double changed = changed_fraction(raw.data(), raw.data() + frame_bytes * (kFrames - 1), pixels);
  std::printf("[ measured ] lowest frame luma variance %.0f, first vs last frame: %.1f %% of pixels changed\n",
              min_variance, 100.0 * changed);
  EXPECT_GT(changed, kMinChangedFraction) << "the last frame is (nearly) the first: the video does not move";
}

// --still T -o X.png writes one PNG of the requested size (read from its header), also at
// odd sizes (allowed for PNG; only video needs even ones) and at the maximum --help states.
TEST_F(RenderTest, StillIsPngOfRequestedSize) {
  const fs::path png = dir_ / "t5.png";
  ASSERT_EQ(run(render_cmd("--still 5 -o '" + png.string() + "'", 320, 240)), 0) << stderr_;
  int w = 0, h = 0;
  ASSERT_TRUE(png_size(png, &w, &h)) << png << " is not a PNG";
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 240);
  Image img;
  ASSERT_TRUE(load_png(png, &img));
  EXPECT_GT(luma_variance(img.rgb.data(), img.rgb.size() / 3), kMinLumaVariance) << "the still is blank";
  EXPECT_EQ(dir_entries(), std::vector<std::string>{"t5.png"}) << "a temporary file was left next to the PNG";

  const fs::path odd = dir_ / "odd.png";
  ASSERT_EQ(run(render_cmd("--still 5 -o '" + odd.string() + "'", 161, 121)), 0) << stderr_;
  ASSERT_TRUE(png_size(odd, &w, &h));
  EXPECT_EQ(w, 161);
  EXPECT_EQ(h, 121);
}

// The maximum size --help states is the one enforced: it renders (a PNG 8192 wide; one
// row strip, so it stays quick), and the next even size is refused (exit 2).
TEST_F(RenderTest, StatedMaximumSizeIsEnforced) {
  ASSERT_EQ(run(std::string("'") + DUALHEX_RENDER_BIN + "' --help >&2"), 0);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(stderr_, m, std::regex(R"(--width INT:INT in \[(\d+) - (\d+)\])")))
      << "--help does not state the width range:\n" << stderr_;
  const int min = std::stoi(m[1]), max = std::stoi(m[2]);
  EXPECT_EQ(min, 16);
  EXPECT_EQ(max, 8192);
  ASSERT_TRUE(std::regex_search(stderr_, m, std::regex(R"(--height INT:INT in \[(\d+) - (\d+)\])")));
  EXPECT_EQ(std::stoi(m[1]), min);
  EXPECT_EQ(std::stoi(m[2]), max);

  const fs::path png = dir_ / "wide.png";
  ASSERT_EQ(run(render_cmd("--still 0 -o '" + png.string() + "'", max, min)), 0) << stderr_;
  int w = 0, h = 0;
  ASSERT_TRUE(png_size(png, &w, &h));
  EXPECT_EQ(w, max);
  EXPECT_EQ(h, min);
  fs::remove(png);
  expect_bad_input(render_cmd("--still 0 -o '" + png.string() + "'", max + 2, min), "--width", "above the maximum");
  expect_bad_input(render_cmd("--still 0 -o '" + png.string() + "'", min, max + 2), "--height", "above the maximum");
}

// 0.5 s at 30 fps is 15 PNG stills, frame_00000..frame_00014, each a real picture.
TEST_F(RenderTest, FramesArePngStillsPacedBySimulatedTime) {
  const fs::path frames = dir_ / "frames";
  ASSERT_EQ(run(render_cmd("--fps 30 --start 4 --duration 0.5 --frames '" + frames.string() + "'")), 0) << stderr_;
  int count = 0;
  for (const auto& e : fs::directory_iterator(frames))
    if (e.path().extension() == ".png") ++count;
  EXPECT_EQ(count, 15);
  for (const char* name : {"frame_00000.png", "frame_00014.png"}) {
    Image img;
    ASSERT_TRUE(load_png(frames / name, &img)) << name;
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 120);
    EXPECT_GT(luma_variance(img.rgb.data(), img.rgb.size() / 3), kMinLumaVariance) << name << " looks blank";
  }
}

// The render's flight is dualhex-sim's: --out-dir's trace.csv is byte for byte the one
// `dualhex-sim run` writes (the renderer only reads the simulation).
TEST_F(RenderTest, TraceEqualsDualhexSim) {
  const fs::path a = dir_ / "render", b = dir_ / "sim";
  ASSERT_EQ(run(render_cmd("--duration 0.2 --start 2 --frames '" + (dir_ / "f").string() + "' --out-dir '" +
                           a.string() + "'")),
            0)
      << stderr_;
  const int sim = run(std::string("'") + DUALHEX_SIM_BIN + "' run '" + kScenario + "' -o '" + b.string() + "'");
  ASSERT_TRUE(sim == 0 || sim == 1) << "dualhex-sim exit " << sim << ": " << stderr_;
  const std::string ta = read_all(a / "trace.csv"), tb = read_all(b / "trace.csv");
  ASSERT_FALSE(ta.empty());
  EXPECT_TRUE(ta == tb) << "trace.csv differs (" << ta.size() << " vs " << tb.size() << " bytes)";
  EXPECT_TRUE(fs::exists(a / "summary.json"));
}

// Without ffmpeg on PATH a video render is bad input (exit 2), before anything is written.
TEST_F(RenderTest, MissingFfmpegIsBadInputAndWritesNothing) {
  const fs::path mp4 = dir_ / "flight.mp4";
  expect_bad_input("PATH=/nonexistent " + render_cmd("--duration 0.1 -o '" + mp4.string() + "'"), "ffmpeg",
                   "no ffmpeg in PATH");
}

// An output that cannot be created is bad input (exit 2, the message names -o and the path),
// found before the flight, for video and for a still.
TEST_F(RenderTest, UnwritableOutputIsBadInputAndWritesNothing) {
  std::vector<std::pair<std::string, std::string>> cases = {
      {(dir_ / "nosuch" / "x").string(), "folder does not exist"},
      // /proc takes no new files, not even from root (whom access(W_OK) lets through).
      {"/proc/dualhex_render_test_x", "folder where no file can be created"},
  };
  const fs::path locked = root_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec, fs::perm_options::replace);
  if (::geteuid() != 0) cases.push_back({(locked / "x").string(), "read-only folder"});  // root writes anyway
  const fs::path file = root_ / "afile";
  std::ofstream(file) << "x";
  cases.push_back({(file / "x").string(), "parent is a file"});

  for (const auto& [stem, why] : cases) {
    expect_bad_input(render_cmd("--duration 0.1 -o '" + stem + ".mp4'"), "-o " + stem + ".mp4", why);
    expect_bad_input(render_cmd("--still 1 -o '" + stem + ".png'"), "-o " + stem + ".png", why);
    EXPECT_FALSE(fs::exists(stem + ".mp4"));
    EXPECT_FALSE(fs::exists(stem + ".png"));
  }
  EXPECT_TRUE(fs::is_empty(locked));
}

// Bad sizes: 0, above the maximum, and odd for video (yuv420p needs even sizes; odd is
// allowed for PNG, StillIsPngOfRequestedSize). Exit 2 naming the option, nothing written.
TEST_F(RenderTest, BadResolutionIsBadInputAndWritesNothing) {
  const std::string mp4 = "-o '" + (dir_ / "x.mp4").string() + "'";
  const std::string png = "--still 1 -o '" + (dir_ / "x.png").string() + "'";
  for (const std::string& out : {mp4, png}) {
    expect_bad_input(render_cmd(out, 0, 120), "--width", "zero width");
    expect_bad_input(render_cmd(out, 160, 0), "--height", "zero height");
    expect_bad_input(render_cmd(out, 8194, 120), "--width", "width above the maximum");
    expect_bad_input(render_cmd(out, 160, 8194), "--height", "height above the maximum");
  }
  if (have("ffmpeg")) {  // the odd-size check comes after the ffmpeg lookup
    expect_bad_input(render_cmd(mp4, 161, 120), "--width 161", "odd width for video");
    expect_bad_input(render_cmd(mp4, 160, 121), "--height 121", "odd height for video");
  }
}

// Other bad options are bad input too: an unknown camera, a time or window past the end.
TEST_F(RenderTest, BadOptionsExitTwo) {
  const std::string png = (dir_ / "x.png").string();
  expect_bad_input(render_cmd("--still 1 --camera nosuchcamera -o '" + png + "'"), "--camera", "unknown camera");
  expect_bad_input(render_cmd("--still 99 -o '" + png + "'"), "--still", "still after the end");
  expect_bad_input(render_cmd("--start 29 --duration 5 --frames '" + (dir_ / "f").string() + "'"), "--start",
                   "window past the end");
}

}  // namespace
