#pragma once
/// @file
/// Minimal PNG output (zlib): 8-bit RGB images and 16-bit grey images (e.g. body ids).

#include <cstdint>
#include <string>
#include <vector>

namespace contactfusion::scene {

/// Writes `rgb` (width × height × 3 bytes, row-major from the top). @throws LoadError.
void WritePngRgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);
/// Writes 16-bit grey values (width × height, row-major from the top). @throws LoadError.
void WritePngGray16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& gray);

/// Reads a 16-bit greyscale, non-interlaced PNG (e.g. a depth image in millimetres).
/// @throws LoadError naming the file for anything else or a corrupt file.
std::vector<std::uint16_t> ReadPngGray16(const std::string& path, int* width, int* height);

}  // namespace contactfusion::scene
