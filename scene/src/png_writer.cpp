#include "contactfusion/scene/png_writer.hpp"

#include <zlib.h>

#include <fstream>

#include "contactfusion/common/error.hpp"

namespace contactfusion::scene {
namespace {

void PutU32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<std::uint8_t>(v >> s));
}

void Chunk(std::vector<std::uint8_t>* png, const char* type, const std::vector<std::uint8_t>& data) {
  PutU32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png->size();
  png->insert(png->end(), type, type + 4);
  png->insert(png->end(), data.begin(), data.end());
  const uLong crc = crc32(0L, png->data() + start, static_cast<uInt>(png->size() - start));
  PutU32(png, static_cast<std::uint32_t>(crc));
}

// Raw scanlines (filter byte 0 each) → a PNG file.
void WritePng(const std::string& path, int width, int height, std::uint8_t bit_depth, std::uint8_t color_type,
              const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  PutU32(&ihdr, static_cast<std::uint32_t>(width));
  PutU32(&ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {bit_depth, color_type, 0, 0, 0});
  Chunk(&png, "IHDR", ihdr);
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> z(size);
  CF_THROW_UNLESS(compress2(z.data(), &size, raw.data(), static_cast<uLong>(raw.size()), 6) == Z_OK, path,
                  ": PNG compression failed");
  z.resize(size);
  Chunk(&png, "IDAT", z);
  Chunk(&png, "IEND", {});
  std::ofstream out(path, std::ios::binary);
  CF_THROW_UNLESS(out.good(), path, ": cannot open for writing");
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  CF_THROW_UNLESS(out.good(), path, ": write failed");
}

}  // namespace

void WritePngRgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  CF_THROW_UNLESS(rgb.size() == static_cast<std::size_t>(width) * height * 3, path, ": image size mismatch");
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(height) * (1 + 3 * width));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + static_cast<std::ptrdiff_t>(y) * width * 3,
               rgb.begin() + static_cast<std::ptrdiff_t>(y + 1) * width * 3);
  }
  WritePng(path, width, height, 8, 2, raw);
}

void WritePngGray16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& gray) {
  CF_THROW_UNLESS(gray.size() == static_cast<std::size_t>(width) * height, path, ": image size mismatch");
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(height) * (1 + 2 * width));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    for (int x = 0; x < width; ++x) {
      const std::uint16_t v = gray[static_cast<std::size_t>(y) * width + x];
      raw.push_back(static_cast<std::uint8_t>(v >> 8));
      raw.push_back(static_cast<std::uint8_t>(v & 0xFF));
    }
  }
  WritePng(path, width, height, 16, 0, raw);
}

}  // namespace contactfusion::scene
