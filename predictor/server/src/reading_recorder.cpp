#include "contactfusion/server/reading_recorder.hpp"

#include <stdexcept>

namespace contactfusion::server {

ReadingRecorder::ReadingRecorder(const std::string& path) : path_(path) {
  const std::filesystem::path p(path);
  image_dir_name_ = p.filename().string() + ".depth";
  image_dir_ = p.parent_path() / image_dir_name_;
  out_.open(p, std::ios::binary | std::ios::trunc);
  if (!out_.good()) throw std::runtime_error(path + ": cannot write the recording");
}

bool ReadingRecorder::Write(const predictor::Reading& r, const std::string& line) {
  if (!ok_) return false;
  std::string depth_file;
  if (r.kind == predictor::Reading::Kind::kDepth && r.depth) {
    std::error_code ec;
    if (images_ == 0) std::filesystem::create_directories(image_dir_, ec);
    char name[32];
    std::snprintf(name, sizeof name, "%08llu.f32", static_cast<unsigned long long>(images_++));
    depth_file = image_dir_name_ + "/" + name;
    std::ofstream f(image_dir_ / name, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(r.depth->depth.data()), static_cast<std::streamsize>(r.depth->depth.size() * sizeof(float)));
    if (!f.good()) ok_ = false;
  }
  out_ << (line.empty() ? predictor::FormatReading(r, depth_file) : line) << '\n';
  ok_ = ok_ && out_.good();
  return ok_;
}

bool ReadingRecorder::Close() {
  out_.flush();
  ok_ = ok_ && out_.good();
  out_.close();
  return ok_;
}

}  // namespace contactfusion::server
