// Where rendered frames go: an ffmpeg process encoding H.264 MP4 through a pipe, or PNG
// files. Both write rows top to bottom, RGB, 8 bits per channel.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace dualhex::render {

// Full path of an executable found in $PATH, or "" (checked before anything is loaded, so a
// missing ffmpeg is reported as bad input at once).
std::string find_in_path(const std::string& name);

// Whether a file could be created at path: its folder exists and a file can be created in it
// (tried: a hidden probe file is created and removed); *error says why not.
bool can_create_file(const std::string& path, std::string* error);

// Encodes raw RGB frames with
//   ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v libx264
//          -pix_fmt yuv420p -preset veryfast -crf 20 -movflags +faststart TMP
// TMP is a hidden sibling of the output; finish() renames it onto the output only when ffmpeg
// exits with status 0. Destroying an unfinished encoder closes the pipe and deletes TMP, so
// a failed or interrupted render leaves no output file.
class VideoEncoder {
 public:
  VideoEncoder() = default;
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // ffmpeg: full path of the executable. width and height must be even (yuv420p).
  bool open(const std::string& ffmpeg, const std::string& path, int width, int height, double fps,
            std::string* error);
  // One frame of width*height*3 bytes. False (with *error) once the pipe is broken.
  bool write(const std::vector<unsigned char>& rgb, std::string* error);
  bool finish(std::string* error);
  const std::string& temp_path() const { return tmp_path_; }

 private:
  void abort();
  std::FILE* pipe_ = nullptr;
  std::string path_, tmp_path_;
  size_t frame_bytes_ = 0;
};

// Writes an RGB image (rows top to bottom) as PNG; false with *error on failure.
bool write_png(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb,
               std::string* error);

}  // namespace dualhex::render
