#include "contactfusion/server/reading_recorder.hpp"

#include "contactfusion/common/output_file.hpp"

#include <stdexcept>

namespace contactfusion::server {

ReadingRecorder::ReadingRecorder(const std::string& path) : path_(path) {
  // Streamed into `<file>.partial` and renamed onto the file at Close: a recording that
  // fails, or a server killed mid-run, never replaces an earlier file (the partial one stays,
  // named so). A device or pipe is written directly.
  const OutputTarget target = ResolveOutput(path);
  target_ = target.path;
  writing_ = target.direct ? target.path : target.path + ".partial";
  const std::filesystem::path p(target.path);
  image_dir_name_ = p.filename().string() + ".depth";
  image_dir_ = p.parent_path() / image_dir_name_;
  // An earlier recording's images would be overwritten by this one's, image by image.
  std::error_code ec;
  if (!target.direct && std::filesystem::exists(image_dir_, ec))
    throw std::runtime_error(path + ": its depth image folder " + image_dir_.string() +
                             " already exists (an earlier recording's images): move it or record under another name");
  out_.open(writing_, std::ios::binary | std::ios::trunc);
  if (!out_.good()) throw std::runtime_error(path + ": cannot write the recording");
  direct_ = target.direct;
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
  if (!out_.is_open()) return ok_;
  out_.flush();
  ok_ = ok_ && out_.good();
  out_.close();
  if (ok_ && !direct_) {  // complete: onto its name (a failed one stays <file>.partial)
    std::error_code ec;
    RenameSynced(writing_, target_, ec);
    ok_ = !ec;
  }
  return ok_;
}

}  // namespace contactfusion::server
