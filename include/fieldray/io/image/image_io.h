// Image files through OpenImageIO, in the image module loaded on first use (image_codec.h;
// docs/design.md §4). `.exr`: float32 R,G,B (the colour-mapped
// image) and M,D,I,C,A (raw properties) plus metadata; `.png`, `.tif`, `.jpg`: 8-bit colour. Every
// write is atomic: a temporary file in the target folder, renamed over the target at the end,
// so an error never leaves a partial file nor touches an existing one.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fieldray/io/image/property_image.h"

namespace fieldray {

/// String metadata written as image attributes ("fieldray:scene", "fieldray:range:hue", …).
using ImageMetadata = std::vector<std::pair<std::string, std::string>>;

/// Throws InputError unless `path` has a supported extension and a folder that exists.
void checkOutputPath(const std::string& path);
/// Whether the extension names a format fieldray writes (.exr, .png, .tif(f), .jp(e)g).
bool isOutputFormat(const std::string& path);

/// The file an output path names: the target of a symbolic link (so the link survives). Throws
/// InputError when it exists and is not a regular file (a device or a folder is never renamed
/// over). Every staged write (images, `convert`'s VDB) renames onto this.
std::string outputTarget(const std::string& path);

/// True for `.exr` (the property image); false for 8-bit colour formats.
bool isPropertyFormat(const std::string& path);

/// One float channel of an `.exr`, width × height values.
struct NamedChannel {
  std::string name;
  const std::vector<float>* values;
};

/// The channels of a property image: M, D, I, C, A, surface.W/T/R/G/B when drawn, and each
/// attribute's name.peak and name.mean.
std::vector<NamedChannel> propertyChannels(const PropertyImage& image);

/// The image attribute of a colour output that counts the legend's rows below the data (when
/// there is one). A property image written before the legend left it never has them, but one
/// written by an older fieldray may: the reader drops them.
inline constexpr const char* kLegendRowsKey = "fieldray:legend_rows";

/// Writes `rgb` (interleaved, [0, 1]) and, for `.exr`, the named float channels after R,G,B.
/// `rgb` may have more rows than the width × height channels: a legend below the data, which
/// the 8-bit formats get (kLegendRowsKey counts its rows) and an `.exr` does not: its every
/// channel, R, G, B included, is width × height (docs/design.md §3).
/// Every path gets the image (its format by extension): each is written to a temporary file
/// beside its target and read back, and only when all succeeded are they renamed into place,
/// so an error replaces no output. A symbolic link is written through to its target; an
/// existing output that is not a regular file is refused.
void writeImages(const std::vector<std::string>& paths, int width, int height,
                 const std::vector<float>& rgb, const std::vector<NamedChannel>& channels,
                 const ImageMetadata& metadata);

void writeImage(const std::string& path, int width, int height, const std::vector<float>& rgb,
                const std::vector<NamedChannel>& channels, const ImageMetadata& metadata);

/// Colour in [0, 1] as the 8-bit formats store it: round(clamp(x) · 255).
std::vector<unsigned char> toEightBit(const std::vector<float>& rgb);

/// An interleaved RGB image as the bytes of a PNG file (a notebook's inline image).
std::vector<unsigned char> encodePng(int width, int height, const std::vector<float>& rgb);

/// Reads the M,D,I,C,A channels (with the surface and attribute channels that are there) and
/// the metadata of an `.exr` written by writeImage.
PropertyImage readPropertyImage(const std::string& path, ImageMetadata& metadata);

}  // namespace fieldray
