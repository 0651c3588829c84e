#include "contactfusion/scene/png_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/file_reader.hpp"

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

std::vector<std::uint16_t> ReadPngGray16(const std::string& path, int* width, int* height) {
  const std::string file = ReadWholeFile(path, "the PNG file");
  const std::vector<std::uint8_t> bytes(file.begin(), file.end());
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  CF_THROW_UNLESS(bytes.size() > 8 && std::equal(signature, signature + 8, bytes.begin()), path, ": not a PNG file");
  auto u32 = [&](std::size_t at) {
    return (std::uint32_t(bytes[at]) << 24) | (std::uint32_t(bytes[at + 1]) << 16) | (std::uint32_t(bytes[at + 2]) << 8) |
           std::uint32_t(bytes[at + 3]);
  };
  std::vector<std::uint8_t> idat;
  int w = 0, h = 0;
  for (std::size_t at = 8; at + 8 <= bytes.size();) {
    const std::uint32_t length = u32(at);
    CF_THROW_UNLESS(at + 12 + length <= bytes.size(), path, ": truncated PNG chunk");
    const std::string type(bytes.begin() + static_cast<std::ptrdiff_t>(at + 4), bytes.begin() + static_cast<std::ptrdiff_t>(at + 8));
    const std::size_t data = at + 8;
    if (type == "IHDR") {
      CF_THROW_UNLESS(length == 13, path, ": IHDR chunk of ", length, " bytes (a PNG's has 13)");
      // The header's size is allocated before the data is inflated: a few bytes claiming a
      // billion rows must not take gigabytes (a fuzzer's find). A depth image is far smaller.
      constexpr std::uint32_t kMaxSide = 4096;
      CF_THROW_UNLESS(u32(data) <= kMaxSide && u32(data + 4) <= kMaxSide, path, ": PNG of ", u32(data), " x ", u32(data + 4),
                      " pixels; at most ", kMaxSide, " a side is read");
      w = static_cast<int>(u32(data));
      h = static_cast<int>(u32(data + 4));
      CF_THROW_UNLESS(bytes[data + 8] == 16 && bytes[data + 9] == 0 && bytes[data + 12] == 0, path,
                      ": expected a 16-bit greyscale, non-interlaced PNG");
    } else if (type == "IDAT") {
      idat.insert(idat.end(), bytes.begin() + static_cast<std::ptrdiff_t>(data),
                  bytes.begin() + static_cast<std::ptrdiff_t>(data + length));
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;
  }
  CF_THROW_UNLESS(w > 0 && h > 0 && !idat.empty(), path, ": PNG has no image data");
  const std::size_t stride = static_cast<std::size_t>(w) * 2;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(h) * (stride + 1));
  uLongf size = static_cast<uLongf>(raw.size());
  CF_THROW_UNLESS(uncompress(raw.data(), &size, idat.data(), static_cast<uLong>(idat.size())) == Z_OK && size == raw.size(),
                  path, ": corrupt PNG image data");
  // Undo the per-row filters (PNG spec §9; bytes per pixel = 2).
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(h) * stride), prev(stride, 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t filter = raw[static_cast<std::size_t>(y) * (stride + 1)];
    const std::uint8_t* src = &raw[static_cast<std::size_t>(y) * (stride + 1) + 1];
    std::uint8_t* row = &pixels[static_cast<std::size_t>(y) * stride];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= 2 ? row[i - 2] : 0, b = prev[i], c = i >= 2 ? prev[i - 2] : 0;
      int value = src[i];
      switch (filter) {
        case 0: break;
        case 1: value += a; break;
        case 2: value += b; break;
        case 3: value += (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          value += (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: CF_THROW_UNLESS(false, path, ": unknown PNG filter ", int(filter));
      }
      row[i] = static_cast<std::uint8_t>(value);
    }
    std::copy(row, row + stride, prev.begin());
  }
  std::vector<std::uint16_t> out(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint16_t>((pixels[2 * i] << 8) | pixels[2 * i + 1]);
  *width = w;
  *height = h;
  return out;
}

}  // namespace contactfusion::scene
