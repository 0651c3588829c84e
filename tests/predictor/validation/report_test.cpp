#include "contactfusion/validation/report.hpp"
#include "contactfusion/validation/grasp_experiment.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* const kChromium = "/usr/bin/chromium";

// ---- Fixtures ----

// A run of three rows over four touches (one dropped), with one view whose voxel classes are
// three separate cubes: discarded (x < 0), above threshold (x ≈ 0), contact (x > 0).
ValidationResults MakeResults() {
  ValidationResults results;
  results.scenario = "synthetic";
  results.seeds = {7, 8};
  RowResult ft;
  ft.name = "Force-torque";
  ft.detected = 2;
  ft.total = 3;
  ft.error_mean_m = 0.0123456789;
  ft.error_sd_m = 0.0045;
  ft.sigma_mean_m = 0.0081;
  ft.false_per_s = 0.123456;
  ft.paper = PaperFigures{13, 15, 0.012, 0.008};
  RowResult fused;
  fused.name = "Fused";
  fused.detected = 3;
  fused.total = 3;
  fused.error_mean_m = 0.006;
  fused.error_sd_m = 0.002;
  fused.sigma_mean_m = 0.004;
  fused.false_per_s = 0.0;
  fused.paper = PaperFigures{15, 15, 0.0061, 0.0042};
  RowResult tactile;
  tactile.name = "Tactile";
  tactile.detected = 1;
  tactile.total = 3;
  tactile.error_mean_m = 0.0152;
  tactile.top1_hit = 0.5;
  tactile.top1_error_m = 0.011;
  tactile.delay_median_s = 0.012;
  tactile.delayed = 2;
  tactile.reliability.resize(10);
  tactile.reliability[8] = {3, 0.85, 2.0 / 3.0};
  tactile.error_sd_m = 0.0;
  tactile.sigma_mean_m = 0.0031;
  tactile.false_per_s = 1.5;
  results.rows = {ft, fused, tactile};
  results.seed_rows = {results.rows, results.rows};  // each seed's rows; the table is their median
  results.seed_rows[1][1].error_mean_m = 0.0071;

  const std::array<std::array<bool, 3>, 3> detected = {{{true, true, false}, {true, true, true}, {false, true, false}}};
  for (int t = 0; t < 3; ++t) {
    TouchResult touch;
    touch.object = t < 2 ? "mug" : "box";
    touch.direction = t;
    touch.approach_W = Eigen::Vector3d(0.0, -1.0, 0.0);
    touch.ground_truth_W = {Eigen::Vector3d(0.4, 0.1 * t, 0.2)};
    if (t == 1) touch.ground_truth_W.push_back(Eigen::Vector3d(0.45, 0.1, 0.21));
    touch.stop_time_s = 1.25 + 0.5 * t;
    for (int r = 0; r < 3; ++r) {
      TouchRowResult row;
      row.detected = detected[r][t];
      row.error_m = row.detected ? 0.004 + 0.003 * t + 0.002 * r : 0.0;
      row.sigma_m = row.detected ? 0.003 + 0.001 * r : 0.0;
      if (row.detected) {
        ReportedContact c;
        c.centroid_W = touch.ground_truth_W.front() + Eigen::Vector3d(row.error_m, 0, 0);
        c.sigma_m = row.sigma_m;
        c.total_likelihood = 2.5;
        c.confidence = 0.8;
        c.sources = {"ft", "tactile"};
        c.link = "finger1_distal";
        row.contacts.push_back(c);
        row.match = {{0, 0}};
        row.strongest = 0;
        row.strongest_distance_m = row.error_m;
      }
      touch.rows.push_back(row);
    }
    results.touches.push_back(touch);
  }
  TouchResult dropped;
  dropped.object = "box";
  dropped.direction = 3;
  dropped.approach_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  dropped.dropped = true;
  dropped.drop_reason = "unreachable </script><!-- & more";  // must not break report.html
  results.touches.push_back(dropped);
  results.dropped = 1;
  results.two_region_touches = 1;

  TouchView view;
  view.touch = 1;
  view.row = "Fused";
  view.voxel_size = 0.005;
  auto cube = [&view](double cx, int n, ViewVoxel::Class cls) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          ViewVoxel voxel;
          voxel.p_W = Eigen::Vector3d(cx + view.voxel_size * i, 0.1 + view.voxel_size * j, 0.2 + view.voxel_size * k);
          voxel.likelihood = 0.1 * (i + j + k);
          voxel.cls = cls;
          view.voxels.push_back(voxel);
        }
      }
    }
  };
  auto mesh = std::make_shared<scene::TriangleMesh>();
  mesh->vertices = {{0.3, 0.1, 0.19}, {0.45, 0.1, 0.19}, {0.3, 0.2, 0.19}};
  mesh->triangles = {{0, 1, 2}};
  scene::PlacedGeometry link_box{scene::Geometry::Box(Eigen::Vector3d(0.02, 0.02, 0.05)), Eigen::Isometry3d::Identity()};
  scene::PlacedGeometry object_mesh{scene::Geometry::Mesh(mesh), Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d link_pose = Eigen::Isometry3d::Identity();
  link_pose.translation() = Eigen::Vector3d(0.36, 0.11, 0.25);
  Eigen::Isometry3d believed = Eigen::Isometry3d::Identity();
  believed.translation() = Eigen::Vector3d(0.01, 0, 0);
  view.bodies = {{ViewBody::Role::kHandLink, "finger1_distal", link_pose, {link_box}},
                 {ViewBody::Role::kObject, "mug", Eigen::Isometry3d::Identity(), {object_mesh}},
                 {ViewBody::Role::kBelievedObject, "mug", believed, {object_mesh}}};
  cube(0.32, 5, ViewVoxel::Class::kDiscarded);
  cube(0.38, 4, ViewVoxel::Class::kAboveThreshold);
  cube(0.44, 4, ViewVoxel::Class::kContact);
  view.contacts_W = {Eigen::Vector3d(0.4475, 0.1075, 0.2075)};
  view.ground_truth_W = {Eigen::Vector3d(0.45, 0.1, 0.235)};
  results.views.push_back(view);
  TouchView second = view;
  second.touch = 0;
  second.row = "Force-torque";
  results.views.push_back(second);
  return results;
}

// ---- Helpers ----

// A fresh folder per test (CTest runs tests in parallel processes); removed at the end unless
// CONTACTFUSION_KEEP_TEST_OUTPUT=1, which keeps it for a look at the report and screenshot.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = ::testing::TempDir() + "validation_report_XXXXXX";
    CF_DEMAND(mkdtemp(pattern.data()) != nullptr);
    path_ = pattern;
  }
  ~ScratchDir() {
    const char* keep = std::getenv("CONTACTFUSION_KEEP_TEST_OUTPUT");
    if (keep != nullptr && std::string(keep) == "1") {
      std::cout << "kept test output in " << path_ << std::endl;
      return;
    }
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string operator/(const std::string& name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

// Counted here, not with the report's DisplayWidth: the test checks the alignment independently.
std::size_t CodePoints(const std::string& line) {
  return static_cast<std::size_t>(
      std::count_if(line.begin(), line.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

bool ReportScriptsInstalled() {
  const ReportScripts scripts;
  return fs::exists(scripts.three_js) && fs::exists(scripts.chart_js);
}

}  // namespace

// Skips (or fails under CONTACTFUSION_REQUIRE_MODELS=1) when Debian's libjs-three and
// libjs-chart.js are not installed; with `chromium` also when Chromium is missing.
#define CF_REQUIRE(available, what)                                                                  \
  if (!(available)) {                                                                                \
    if (::contactfusion::test::ModelsRequired()) {                                                   \
      FAIL() << (what) << " is missing and CONTACTFUSION_REQUIRE_MODELS=1";                            \
    } else {                                                                                         \
      GTEST_SKIP() << (what) << " not installed (apt-get install -y chromium libjs-three libjs-chart.js)"; \
    }                                                                                                \
  }

namespace {

// ---- A minimal PNG decoder: 8-bit RGB or RGBA, not interlaced, filter types 0–4 ----

struct Image {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes a pixel
  std::array<int, 3> At(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

std::uint32_t U32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

int Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// Empty image (width 0) with `error` set when the file is not a PNG this decoder reads.
Image DecodePng(const std::string& path, std::string* error) {
  const std::string file = ReadFile(path);
  Image image;
  if (file.size() < 8 || file.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
    *error = path + ": not a PNG file";
    return {};
  }
  int channels = 0;
  std::string idat;
  for (std::size_t at = 8; at + 8 <= file.size();) {
    const std::uint32_t length = U32(file, at);
    const std::string type = file.substr(at + 4, 4);
    if (at + 12 + length > file.size()) break;
    const std::string data = file.substr(at + 8, length);
    if (type == "IHDR") {
      image.width = static_cast<int>(U32(data, 0));
      image.height = static_cast<int>(U32(data, 4));
      const int depth = static_cast<unsigned char>(data[8]), colour = static_cast<unsigned char>(data[9]);
      const int interlace = static_cast<unsigned char>(data[12]);
      channels = colour == 2 ? 3 : colour == 6 ? 4 : 0;
      if (depth != 8 || channels == 0 || interlace != 0) {
        *error = path + ": unsupported PNG (bit depth " + std::to_string(depth) + ", colour type " +
                 std::to_string(colour) + ", interlace " + std::to_string(interlace) + ")";
        return {};
      }
    } else if (type == "IDAT") {
      idat += data;
    }
    at += 12 + length;
  }
  const std::size_t stride = static_cast<std::size_t>(image.width) * channels;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(image.height) * (stride + 1));
  uLongf size = static_cast<uLongf>(raw.size());
  if (channels == 0 || uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()),
                                  static_cast<uLong>(idat.size())) != Z_OK ||
      size != raw.size()) {
    *error = path + ": bad PNG image data";
    return {};
  }
  std::vector<std::uint8_t> previous(stride, 0), line(stride);
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* in = raw.data() + static_cast<std::size_t>(y) * (stride + 1);
    const int filter = in[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? line[i - channels] : 0;
      const int b = previous[i];
      const int c = i >= static_cast<std::size_t>(channels) ? previous[i - channels] : 0;
      const int prediction = filter == 1   ? a
                             : filter == 2 ? b
                             : filter == 3 ? (a + b) / 2
                             : filter == 4 ? Paeth(a, b, c)
                                           : 0;
      line[i] = static_cast<std::uint8_t>(in[1 + i] + prediction);
    }
    for (int x = 0; x < image.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x) + k] = line[static_cast<std::size_t>(x) * channels + k];
      }
    }
    previous.swap(line);
  }
  return image;
}

// ---- Headless Chromium (predictor/validation/README.md "Reading the report") ----

struct ChromiumRun {
  int status{-1};
  std::string dom;  // --dump-dom output
  std::string log;  // stderr
};

// Runs Chromium on `html` in `dir` with the flags of predictor/validation/README.md plus `extra`, HOME and XDG folders
// and the profile fresh inside `dir`; stdout (the DOM) and stderr are captured.
ChromiumRun RunChromium(const ScratchDir& dir, const std::string& html, const std::string& name,
                        const std::string& extra) {
  const std::string home = dir / (name + "_home");
  const std::string profile = dir / (name + "_profile");
  fs::create_directories(home);
  fs::create_directories(profile);
  const std::string dom = dir / (name + "_dom.html");
  const std::string log = dir / (name + "_chromium.log");
  const std::string command = "HOME='" + home + "' XDG_CONFIG_HOME='" + home + "/.config' XDG_CACHE_HOME='" + home +
                              "/.cache' timeout 50 " + kChromium +
                              " --headless --no-sandbox --disable-gpu --use-angle=swiftshader"
                              " --enable-unsafe-swiftshader --disable-background-networking"
                              " --disable-component-update --disable-sync --no-first-run"
                              " --window-size=1280,900 --virtual-time-budget=5000 --user-data-dir='" +
                              profile + "' " + extra + " 'file://" + html + "' >'" + dom + "' 2>'" + log + "'";
  ChromiumRun run;
  run.status = std::system(command.c_str());
  run.dom = ReadFile(dom);
  run.log = ReadFile(log);
  return run;
}

// The text of the element with `id` in a dumped DOM (empty when absent). Plain string search:
// the DOM holds the inlined libraries (1 MB), too much for std::regex.
std::string ElementText(const std::string& dom, const std::string& id) {
  const std::size_t at = dom.find("id=\"" + id + "\"");
  const std::size_t open_end = at == std::string::npos ? at : dom.find('>', at);
  const std::size_t close = open_end == std::string::npos ? open_end : dom.find('<', open_end);
  return close == std::string::npos ? std::string() : dom.substr(open_end + 1, close - open_end - 1);
}

struct PixelCounts {
  int black{0}, green{0}, red{0}, blue{0};
};

// Pixels inside [x0, x1) × [y0, y1) by hue: the voxel classes' #000000, #00c000, #e00000 and the
// ground truth's #0050ff, shaded by the Lambert lights but with their dominant channel kept.
PixelCounts CountClassPixels(const Image& image, int x0, int y0, int x1, int y1) {
  PixelCounts counts;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const auto [r, g, b] = image.At(x, y);
      if (r <= 24 && g <= 24 && b <= 24) ++counts.black;
      if (g >= 96 && 4 * r <= g && 4 * b <= g) ++counts.green;
      if (r >= 96 && 4 * g <= r && 4 * b <= r) ++counts.red;
      if (b >= 96 && 4 * r <= b && 2 * g <= b) ++counts.blue;
    }
  }
  return counts;
}

// Pixels within ±2 of `colour` outside the box [x0, x1) × [y0, y1).
int CountColourOutside(const Image& image, std::array<int, 3> colour, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (x >= x0 && x < x1 && y >= y0 && y < y1) continue;
      const auto p = image.At(x, y);
      if (std::abs(p[0] - colour[0]) <= 2 && std::abs(p[1] - colour[1]) <= 2 && std::abs(p[2] - colour[2]) <= 2) ++n;
    }
  }
  return n;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// ---- results.json / timing.json ----

TEST(ValidationReportTest, ResultsJsonIsByteIdenticalAndHasTheContractsKeys) {
  const ScratchDir dir;
  const ValidationResults results = MakeResults();
  WriteResultsJson(results, dir / "a.json");
  WriteResultsJson(results, dir / "b.json");
  const std::string a = ReadFile(dir / "a.json");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, ReadFile(dir / "b.json"));

  // Float noise far below the rounding (1e-6 m, 1e-4 /s) does not change a byte.
  ValidationResults noisy = results;
  noisy.rows[0].error_mean_m += 1e-12;
  noisy.rows[0].false_per_s -= 1e-11;
  noisy.touches[1].ground_truth_W[0].x() += 1e-13;
  noisy.touches[2].rows[1].sigma_m += 1e-12;
  WriteResultsJson(noisy, dir / "noisy.json");
  EXPECT_EQ(a, ReadFile(dir / "noisy.json"));

  const Json json = Json::parse(a);
  EXPECT_EQ(Keys(json), (std::vector<std::string>{"scenario", "seeds", "rows", "seed_rows", "touches", "dropped",
                                                  "two_region_touches"}));
  ASSERT_EQ(json["seed_rows"].size(), 2u);
  EXPECT_EQ(json["seed_rows"][1]["seed"], 8);
  ASSERT_EQ(json["seed_rows"][1]["rows"].size(), 3u);
  EXPECT_EQ(json["seed_rows"][1]["rows"][1]["error_mean_m"].get<double>(), 0.0071);
  EXPECT_EQ(json["seed_rows"][0]["rows"][0].count("paper"), 0u) << "the paper's figures once, in rows";
  EXPECT_EQ(json["scenario"], "synthetic");
  EXPECT_EQ(json["seeds"], Json::array({7, 8}));
  EXPECT_EQ(json["dropped"], 1);
  EXPECT_EQ(json["two_region_touches"], 1);
  EXPECT_EQ(json.count("views"), 0u) << "views go into report.html only";
  ASSERT_EQ(json["rows"].size(), 3u);
  EXPECT_EQ(Keys(json["rows"][0]), (std::vector<std::string>{"name", "detected", "total", "error_mean_m", "error_sd_m",
                                                             "sigma_mean_m", "recall", "precision", "spurious_per_touch",
                                                             "top1_hit", "top1_error_m", "delay_median_s",
                                                             "calibration_error", "false_per_s", "reliability", "paper"}));
  EXPECT_EQ(Keys(json["rows"][0]["paper"]), (std::vector<std::string>{"detected", "total", "error_m", "sigma_m"}));
  EXPECT_EQ(json["rows"][2].count("paper"), 0u) << "Tactile has no paper figures";
  EXPECT_EQ(json["rows"][0]["error_mean_m"].get<double>(), 0.012346);  // rounded to 1e-6 m
  EXPECT_EQ(json["rows"][0]["false_per_s"].get<double>(), 0.1235);     // rounded to 1e-4 /s
  EXPECT_NE(a.find("\"error_mean_m\": 0.012346,"), std::string::npos) << "shortest decimal form";

  ASSERT_EQ(json["touches"].size(), 4u);
  const Json& touch = json["touches"][1];
  EXPECT_EQ(Keys(touch), (std::vector<std::string>{"object", "direction", "approach", "dropped", "drop_reason",
                                                   "ground_truth", "stop_time_s", "rows"}));
  EXPECT_EQ(touch["ground_truth"], Json::parse("[[0.4, 0.1, 0.2], [0.45, 0.1, 0.21]]"));
  EXPECT_EQ(touch["approach"], Json::parse("[0.0, -1.0, 0.0]"));
  ASSERT_EQ(touch["rows"].size(), 3u);
  EXPECT_EQ(Keys(touch["rows"][0]), (std::vector<std::string>{"name", "measured", "detected", "error_m", "sigma_m", "strongest",
                                                              "strongest_distance_m", "delay_s", "contacts", "match"}));
  // Every contact of the measuring cycle and the matching, so the figures can be recomputed.
  const Json& kept = touch["rows"][0]["contacts"];
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(Keys(kept[0]), (std::vector<std::string>{"centroid", "sigma_m", "total_likelihood", "peak_likelihood",
                                                     "confidence", "sources", "link"}));
  EXPECT_EQ(kept[0]["sources"], Json::parse(R"(["ft", "tactile"])"));
  EXPECT_EQ(touch["rows"][0]["match"], Json::parse("[[0, 0]]"));
  EXPECT_EQ(touch["rows"][2]["name"], "Tactile");
  EXPECT_EQ(touch["rows"][2]["detected"], true);
  const Json& dropped = json["touches"][3];
  EXPECT_EQ(dropped["dropped"], true);
  EXPECT_EQ(dropped["drop_reason"], "unreachable </script><!-- & more");
  EXPECT_TRUE(dropped["rows"].empty());
}

TEST(ValidationReportTest, ResultsJsonRejectsATouchWithTheWrongNumberOfRows) {
  ValidationResults results = MakeResults();
  results.touches[2].rows.pop_back();
  EXPECT_THROWS_MESSAGE(ResultsJson(results), LoadError,
                        R"(touches\[2\] \(box, direction 2\): got 2 row results, expected 3)");
}

TEST(ValidationReportTest, TimingJsonHasTheWallClockFigures) {
  const ScratchDir dir;
  ValidationTiming timing;
  timing.total_s = 12.34567;
  timing.simulation_s = 10.0;
  timing.fusion_s = 2.0004;
  timing.jobs = 4;
  WriteTimingJson(timing, dir / "timing.json");
  const Json json = Json::parse(ReadFile(dir / "timing.json"));
  EXPECT_EQ(Keys(json), (std::vector<std::string>{"total_s", "simulation_s", "fusion_s", "jobs"}));
  EXPECT_EQ(json["total_s"].get<double>(), 12.346);
  EXPECT_EQ(json["jobs"], 4);
}

TEST(ValidationReportTest, WritersNameAnUnwritablePath) {
  EXPECT_THROWS_MESSAGE(WriteResultsJson(MakeResults(), "/nonexistent/dir/results.json"), LoadError,
                        "/nonexistent/dir/results.json: cannot open for writing");
}

// ---- Terminal table ----

TEST(ValidationReportTest, TableTextShowsRowsAndPaperFiguresInAlignedColumns) {
  const std::string text = TableText(MakeResults());
  for (const char* expected : {"Force-torque", "Fused", "Tactile", "2/3 (67%)", "1.23 \u00b1 0.45", "0.81", "0.123",
                               "13/15 (87%)", "1.20", "0.80", "15/15 (100%)", "0.61", "0.42", "Paper \u03b5 [cm]"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << text;
  }
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 6u) << text;  // summary, header, rule, three rows
  EXPECT_NE(lines[0].find("synthetic"), std::string::npos);
  // The paper columns are right-aligned, so every line of the table ends in the same column.
  for (std::size_t i = 2; i < lines.size(); ++i) EXPECT_EQ(CodePoints(lines[i]), CodePoints(lines[1])) << text;
  // Tactile has no paper figures: a dash in each of the three paper columns (and none else).
  EXPECT_EQ(Count(lines[5], "\u2014"), 3u) << lines[5];
  EXPECT_EQ(lines[5].substr(lines[5].size() - 3), "\u2014");
  // Columns line up: "Fused" row's detected cell ends where the header's "Detected" ends.
  const std::size_t header_end = lines[1].find("Detected") + std::string("Detected").size();
  EXPECT_EQ(lines[4].find("3/3 (100%)") + std::string("3/3 (100%)").size(), header_end) << text;
}

// ---- report.html (static content) ----

TEST(ValidationReportTest, ReportHtmlInlinesTheScriptsAndEmbedsTheResultsJson) {
  CF_REQUIRE(ReportScriptsInstalled(), "libjs-three / libjs-chart.js");
  const ScratchDir dir;
  const ValidationResults results = MakeResults();
  WriteReportHtml(results, dir / "report.html");
  const std::string html = ReadFile(dir / "report.html");
  WriteReportHtml(results, dir / "again.html");
  EXPECT_EQ(html, ReadFile(dir / "again.html")) << "report.html is deterministic";

  // Five script elements (data, three.js, Chart.js, the 3D view's camera, the page's) and no
  // other "</script": the drop reason's "</script>" and anything in the libraries are escaped.
  const std::string lower = Lower(html);
  EXPECT_EQ(Count(lower, "<script"), 5u);
  EXPECT_EQ(Count(lower, "</script"), 5u);
  EXPECT_EQ(Count(lower, "</script>\n"), 5u);
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos) << "three.js r111 inlined";
  EXPECT_NE(html.find("Chart.js v3.9.1"), std::string::npos) << "Chart.js 3.9.1 inlined";
  EXPECT_EQ(html.find("src=\""), std::string::npos) << "no external script or image";

  // The embedded data are results.json plus the views.
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const std::size_t begin = html.find(open);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  Json data = Json::parse(html.substr(begin + open.size(), end - begin - open.size()));
  ASSERT_EQ(data.count("views"), 1u);
  ASSERT_EQ(data["views"].size(), 2u);
  EXPECT_EQ(data["views"][0]["voxels"].size(), 125u + 64u + 64u);
  EXPECT_EQ(data["views"][0]["voxels"][0], Json::parse("[0.32, 0.1, 0.2, 0, 0.0]"));
  // The bodies: the hand link's box, the object's mesh (once, in "meshes") and its believed pose.
  const Json& bodies = data["views"][0]["bodies"];
  ASSERT_EQ(bodies.size(), 3u);
  EXPECT_EQ(bodies[0]["role"], "hand");
  EXPECT_EQ(bodies[0]["shapes"][0]["kind"], "box");
  EXPECT_EQ(bodies[1]["role"], "object");
  EXPECT_EQ(bodies[2]["role"], "believed");
  EXPECT_EQ(bodies[1]["shapes"][0]["mesh"], "m0");
  EXPECT_EQ(bodies[2]["shapes"][0]["mesh"], "m0") << "one mesh, sent once";
  EXPECT_EQ(data["meshes"]["m0"]["triangles"].size(), 3u);
  EXPECT_EQ(bodies[2]["pose"][3], 0.01) << "the belief 1 cm off in x";
  data.erase("views");
  data.erase("meshes");
  EXPECT_EQ(data, ResultsJson(results));

  // The table is in the page without JavaScript, with the paper's figures beside.
  EXPECT_NE(html.find("<td class=\"name\">Force-torque</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"paper\">13/15 (87%)</td>"), std::string::npos);
  EXPECT_NE(html.find("id=\"webgl-status\""), std::string::npos);
  EXPECT_NE(html.find("id=\"chart-status\""), std::string::npos);
}

TEST(ValidationReportTest, ReportHtmlNamesAMissingScriptAndItsPackage) {
  ReportScripts scripts;
  scripts.three_js = "/nonexistent/three.min.js";
  EXPECT_THROWS_MESSAGE(WriteReportHtml(MakeResults(), ::testing::TempDir() + "unused_report.html", scripts), LoadError,
                        "/nonexistent/three.min.js: .*libjs-three");
  scripts = ReportScripts{};
  scripts.chart_js = "/nonexistent/chart.min.js";
  EXPECT_THROWS_MESSAGE(WriteReportHtml(MakeResults(), ::testing::TempDir() + "unused_report.html", scripts), LoadError,
                        "/nonexistent/chart.min.js: .*libjs-chart\\.js");
}

TEST(ValidationReportTest, ReportHtmlRejectsAViewOfAnUnknownTouch) {
  CF_REQUIRE(ReportScriptsInstalled(), "libjs-three / libjs-chart.js");
  ValidationResults results = MakeResults();
  results.views[1].touch = 9;
  EXPECT_THROWS_MESSAGE(WriteReportHtml(results, ::testing::TempDir() + "unused_report.html"), LoadError,
                        R"(views\[1\]\.touch: got 9, expected an index into the 4 touches)");
}

// ---- report.html in headless Chromium ----

TEST(ValidationReportTest, ScreenshotShowsVoxelClassesAndChart) {
  CF_REQUIRE(ReportScriptsInstalled(), "libjs-three / libjs-chart.js");
  CF_REQUIRE(fs::exists(kChromium), kChromium);
  const ScratchDir dir;
  const std::string html = dir / "report.html";
  WriteReportHtml(MakeResults(), html);
  const std::string png = dir / "screenshot.png";
  const auto start = std::chrono::steady_clock::now();
  const ChromiumRun run = RunChromium(dir, html, "webgl", "--screenshot='" + png + "' --dump-dom");
  std::cout << "chromium (screenshot + DOM): " << SecondsSince(start) << " s" << std::endl;
  ASSERT_EQ(run.status, 0) << run.log;

  // The page's script ran: both status lines say what was drawn.
  EXPECT_EQ(ElementText(run.dom, "webgl-status"),
            "3D view: 253 voxels (125 discarded, 64 above threshold, 64 contact), 1 condensed contact, "
            "1 ground-truth region, 3 bodies");
  EXPECT_EQ(ElementText(run.dom, "reliability-status"), "Reliability diagram: 1 row (point size: contacts in the bin)");
  EXPECT_EQ(ElementText(run.dom, "chart-status"), "Chart drawn: 3 rows, 9 touch slots");

  std::string error;
  const Image image = DecodePng(png, &error);
  ASSERT_EQ(image.width, 1280) << error;
  ASSERT_EQ(image.height, 900);

  // The 3D view is where the renderer's clear colour #f4f6f8 is.
  int x0 = image.width, y0 = image.height, x1 = 0, y1 = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.At(x, y) == std::array<int, 3>{0xf4, 0xf6, 0xf8}) {
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x + 1);
        y1 = std::max(y1, y + 1);
      }
    }
  }
  ASSERT_GT(x1 - x0, 400) << "no 3D view background in the screenshot";
  ASSERT_GT(y1 - y0, 300);
  EXPECT_GT(x0, image.width / 3) << "3D view on the right";

  // Each voxel class shows up as a sizeable patch (each cube is thousands of pixels).
  const PixelCounts in_view = CountClassPixels(image, x0, y0, x1, y1);
  std::cout << "3D view [" << x0 << ", " << x1 << ") x [" << y0 << ", " << y1 << "): black " << in_view.black
            << ", green " << in_view.green << ", red " << in_view.red << ", blue " << in_view.blue << " pixels"
            << std::endl;
  EXPECT_GT(in_view.black, 1000) << "discarded voxels (black)";
  EXPECT_GT(in_view.green, 1000) << "voxels above threshold (green)";
  EXPECT_GT(in_view.red, 1000) << "contact voxels (red)";
  EXPECT_GT(in_view.blue, 100) << "ground-truth marker (blue)";

  // The chart, left of the 3D view, has the ε (#1f77b4) and σ (#ff7f0e) bars.
  const int error_bars = CountColourOutside(image, {0x1f, 0x77, 0xb4}, x0, y0, x1, y1);
  const int sigma_bars = CountColourOutside(image, {0xff, 0x7f, 0x0e}, x0, y0, x1, y1);
  std::cout << "chart: " << error_bars << " ε and " << sigma_bars << " σ bar pixels" << std::endl;
  EXPECT_GT(error_bars, 2000);
  EXPECT_GT(sigma_bars, 1000);
}

TEST(ValidationReportTest, WithoutWebGlThe3dViewSaysSo) {
  CF_REQUIRE(ReportScriptsInstalled(), "libjs-three / libjs-chart.js");
  CF_REQUIRE(fs::exists(kChromium), kChromium);
  const ScratchDir dir;
  const std::string html = dir / "report.html";
  WriteReportHtml(MakeResults(), html);
  const auto start = std::chrono::steady_clock::now();
  // --disable-3d-apis makes canvas.getContext('webgl') return null (so does --disable-webgl).
  const ChromiumRun run = RunChromium(dir, html, "nowebgl", "--disable-3d-apis --dump-dom");
  std::cout << "chromium (DOM without WebGL): " << SecondsSince(start) << " s" << std::endl;
  ASSERT_EQ(run.status, 0) << run.log;
  EXPECT_NE(run.dom.find("<p id=\"webgl-status\" class=\"status unavailable\">WebGL is unavailable in this browser: "
                         "the 3D view cannot be drawn</p>"),
            std::string::npos)
      << "status: '" << ElementText(run.dom, "webgl-status") << "'";
  // The chart needs no WebGL.
  EXPECT_EQ(ElementText(run.dom, "chart-status"), "Chart drawn: 3 rows, 9 touch slots");
}

// The grasping report's 3D view draws in a browser (WebGL by SwiftShader) and says what it shows.
TEST(GraspReportTest, The3dViewDrawsATrialAndSaysWhatItShows) {
  CF_REQUIRE(ReportScriptsInstalled(), "libjs-three / libjs-chart.js");
  CF_REQUIRE(fs::exists(kChromium), kChromium);
  GraspResults r;
  r.scenario = "grasp_test";
  r.seeds = {1};
  r.object_radius = 0.03;
  r.object_height = 0.2;
  r.object_base_z = -0.1;
  r.controllers.push_back({"fused", 1, 1, 0.001, 1.0, 6.0});
  GraspTrialResult t;
  t.seed = 1;
  GraspOutcome o;
  o.success = true;
  o.acted.push_back({2.0, Eigen::Vector3d(0.6, 0.04, 0.85), false, 0.07, 0.04, true});
  t.controllers.push_back(o);
  r.trials.push_back(t);
  GraspView v;
  v.seed = 1;
  v.controller = "fused";
  for (int i = 0; i < 50; ++i) {
    v.t.push_back(0.02 * i);
    v.hand_W.emplace_back(0.45 + 0.003 * i, 0.0, 0.85);
    v.object_W.emplace_back(0.62, 0.02, 0.85);
    v.believed_W.emplace_back(0.62, -0.02, 0.85);
    v.phase.emplace_back("approach");
  }
  v.acted = o.acted;
  r.views.push_back(v);
  const ScratchDir dir;
  const std::string html = dir / "grasp.html";
  WriteGraspReportHtml(r, html);
  const ChromiumRun run = RunChromium(dir, html, "grasp", "--dump-dom");
  ASSERT_EQ(run.status, 0) << run.log;
  const std::string status = ElementText(run.dom, "webgl-status");
  EXPECT_EQ(status.rfind("3D view: fused", 0), 0u) << "status: '" << status << "'\n" << run.log;
  EXPECT_NE(status.find("50 samples"), std::string::npos) << status;
  EXPECT_NE(status.find("1 contact(s) acted on"), std::string::npos) << status;
  const ChromiumRun off = RunChromium(dir, html, "grasp_nowebgl", "--disable-3d-apis --dump-dom");
  EXPECT_NE(ElementText(off.dom, "webgl-status").find("WebGL is not available"), std::string::npos);
}

}  // namespace contactfusion::predictor
