// dualhex-render end to end: PNG frames, an MP4 through ffmpeg, the trace against
// dualhex-sim's, and the missing-ffmpeg path. Runs the built binaries (paths from CMake:
// DUALHEX_RENDER_BIN, DUALHEX_SIM_BIN) on scenarios/paper_circle.xml at 160x120.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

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

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "dualhex_render_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // Runs a shell command line; returns its exit status (-1 if it did not exit normally).
  static int run(const std::string& cmd) {
    const int status = std::system(("{ " + cmd + "; } >/dev/null 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::string render_cmd(const std::string& args) {
    return std::string("'") + DUALHEX_RENDER_BIN + "' '" + kScenario + "' --width 160 --height 120 " + args;
  }
  static std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  fs::path dir_;
};

// 0.5 s at 30 fps is 15 PNG stills, frame_00000..frame_00014, each a real picture (many
// colours, the HUD and the scene), not a blank buffer.
TEST_F(RenderTest, FramesArePngStillsPacedBySimulatedTime) {
  const fs::path frames = dir_ / "frames";
  ASSERT_EQ(run(render_cmd("--fps 30 --start 4 --duration 0.5 --frames '" + frames.string() + "'")), 0);
  int count = 0;
  for (const auto& e : fs::directory_iterator(frames))
    if (e.path().extension() == ".png") ++count;
  EXPECT_EQ(count, 15);
  for (const char* name : {"frame_00000.png", "frame_00014.png"}) {
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load((frames / name).string().c_str(), &w, &h, &n, 3);
    ASSERT_NE(img, nullptr) << name;
    EXPECT_EQ(w, 160);
    EXPECT_EQ(h, 120);
    std::set<unsigned> colours;
    for (int i = 0; i < w * h; ++i) colours.insert(img[3 * i] << 16 | img[3 * i + 1] << 8 | img[3 * i + 2]);
    stbi_image_free(img);
    EXPECT_GT(colours.size(), 50u) << name << " looks blank";
  }
}

// An MP4 through ffmpeg: 0.3 s -> 9 frames of 160x120; only the final file remains.
TEST_F(RenderTest, VideoThroughFfmpeg) {
  if (run("command -v ffmpeg") != 0) GTEST_SKIP() << "ffmpeg not installed";
  const fs::path mp4 = dir_ / "flight.mp4";
  ASSERT_EQ(run(render_cmd("--start 1 --duration 0.3 -o '" + mp4.string() + "'")), 0);
  ASSERT_TRUE(fs::exists(mp4));
  EXPECT_GT(fs::file_size(mp4), 0u);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) ++files, (void)e;
  EXPECT_EQ(files, 1) << "a temporary file was left next to the video";
  if (run("command -v ffprobe") != 0) return;
  const fs::path probe = dir_ / "probe.txt";
  ASSERT_EQ(run("ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=width,height,nb_read_frames "
                "-of csv=p=0 '" + mp4.string() + "' > '" + probe.string() + "'"),
            0);
  std::string out = read_all(probe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  EXPECT_EQ(out, "160,120,9");
}

// The render's flight is dualhex-sim's: --out-dir's trace.csv is byte for byte the one
// `dualhex-sim run` writes (the renderer only reads the simulation).
TEST_F(RenderTest, TraceEqualsDualhexSim) {
  const fs::path a = dir_ / "render", b = dir_ / "sim";
  ASSERT_EQ(run(render_cmd("--duration 0.2 --start 2 --frames '" + (dir_ / "f").string() + "' --out-dir '" +
                           a.string() + "'")),
            0);
  const int sim = run(std::string("'") + DUALHEX_SIM_BIN + "' run '" + kScenario + "' -o '" + b.string() + "'");
  ASSERT_TRUE(sim == 0 || sim == 1) << "dualhex-sim exit " << sim;
  const std::string ta = read_all(a / "trace.csv"), tb = read_all(b / "trace.csv");
  ASSERT_FALSE(ta.empty());
  EXPECT_TRUE(ta == tb) << "trace.csv differs (" << ta.size() << " vs " << tb.size() << " bytes)";
  EXPECT_TRUE(fs::exists(a / "summary.json"));
}

// Without ffmpeg on PATH a video render is bad input (exit 2), before anything is written.
TEST_F(RenderTest, MissingFfmpegIsBadInputAndWritesNothing) {
  const fs::path mp4 = dir_ / "flight.mp4";
  EXPECT_EQ(run("PATH=/nonexistent " + render_cmd("--duration 0.1 -o '" + mp4.string() + "'")), 2);
  EXPECT_FALSE(fs::exists(mp4));
  EXPECT_TRUE(fs::is_empty(dir_));
}

// Bad options are bad input too: an unknown camera, a window past the end, odd video sizes.
TEST_F(RenderTest, BadOptionsExitTwo) {
  const std::string png = (dir_ / "x.png").string();
  EXPECT_EQ(run(render_cmd("--still 1 --camera nosuchcamera -o '" + png + "'")), 2);
  EXPECT_EQ(run(render_cmd("--still 99 -o '" + png + "'")), 2);
  EXPECT_EQ(run(render_cmd("--start 29 --duration 5 --frames '" + dir_.string() + "'")), 2);
  EXPECT_EQ(run(std::string("'") + DUALHEX_RENDER_BIN + "' '" + kScenario + "' --width 161 -o '" +
                (dir_ / "x.mp4").string() + "'"),
            2);
  EXPECT_FALSE(fs::exists(png));
}

}  // namespace
