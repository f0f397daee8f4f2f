// SPDX-License-Identifier: BSD-3-Clause
#include "imageheader.h"

#include "core/format.h"

#include <cctype>
#include <optional>

namespace coil::vision {

namespace {

std::uint32_t be16(std::string_view b, std::size_t at)
{
    return (std::uint32_t(std::uint8_t(b[at])) << 8) | std::uint8_t(b[at + 1]);
}
std::uint32_t be32(std::string_view b, std::size_t at) { return (be16(b, at) << 16) | be16(b, at + 2); }
std::uint32_t le16(std::string_view b, std::size_t at)
{
    return (std::uint32_t(std::uint8_t(b[at + 1])) << 8) | std::uint8_t(b[at]);
}
std::uint32_t le32(std::string_view b, std::size_t at) { return (le16(b, at + 2) << 16) | le16(b, at); }
std::uint32_t le24(std::string_view b, std::size_t at) { return le16(b, at) | (std::uint32_t(std::uint8_t(b[at + 2])) << 16); }

Result<ImageHeader> png(std::string_view b, const std::string &path)
{
    if (b.size() < 33 || b.substr(12, 4) != "IHDR")
        return Error{path + ": is a PNG without its IHDR header: truncated or damaged"};
    // Walk the chunks to IEND: a PNG cut short is named here, not by libpng's own words on
    // stderr and a decoder's empty image.
    std::size_t at = 8;
    while (true) {
        if (at + 12 > b.size())
            return Error{format("{}: is a PNG cut short at byte {} of its chunks (no IEND): truncated", path, b.size())};
        const std::uint64_t length = be32(b, at);
        const std::string_view type = b.substr(at + 4, 4);
        if (at + 12 + length > b.size())
            return Error{format("{}: is a PNG cut short inside its {} chunk ({} of {} bytes there): truncated", path,
                                quote(type, '\''), b.size() - at - 8, length)};
        if (type == "IEND")
            break;
        at += 12 + std::size_t(length);
    }
    return ImageHeader{"PNG", be32(b, 16), be32(b, 20)};
}

bool isFrameMarker(std::uint8_t m)
{
    // SOF0–SOF15, less DHT (C4), JPG (C8) and DAC (CC).
    return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

Result<ImageHeader> jpeg(std::string_view b, const std::string &path)
{
    // Walk the marker segments from SOI to EOI. Entropy-coded data after each SOS is
    // scanned for the next marker (an 0xFF not followed by a stuffed 0x00 or a restart
    // marker); running out of bytes before EOI means the file was cut short.
    std::optional<ImageHeader> header;
    std::size_t at = 2;
    auto truncated = [&](std::string_view where) {
        return Error{format("{}: is a JPEG cut short ({} of its {} bytes read, {}): truncated", path, at, b.size(),
                            where)};
    };
    while (true) {
        if (at >= b.size())
            return truncated("no end-of-image marker");
        if (std::uint8_t(b[at]) != 0xFF)
            return Error{format("{}: is a damaged JPEG (byte {} is not a marker)", path, at)};
        while (at < b.size() && std::uint8_t(b[at]) == 0xFF)
            ++at; // fill bytes
        if (at >= b.size())
            return truncated("no end-of-image marker");
        const std::uint8_t marker = std::uint8_t(b[at++]);
        if (marker == 0xD9) {
            if (!header)
                return Error{path + ": is a JPEG without a frame header"};
            return *header;
        }
        if ((marker >= 0xD0 && marker <= 0xD7) || marker == 0x01)
            continue; // standalone markers
        if (at + 2 > b.size())
            return truncated("inside a segment header");
        const std::size_t length = be16(b, at);
        if (length < 2)
            return Error{format("{}: is a damaged JPEG (a segment of length {} at byte {})", path, length, at)};
        if (at + length > b.size())
            return truncated("inside a segment");
        if (isFrameMarker(marker) && !header) {
            if (length < 8)
                return Error{format("{}: is a damaged JPEG (a frame header of {} bytes)", path, length)};
            header = ImageHeader{"JPEG", be16(b, at + 5), be16(b, at + 3)};
        }
        at += length;
        if (marker != 0xDA)
            continue;
        // Entropy-coded data up to the next marker.
        while (true) {
            const auto ff = b.find('\xFF', at);
            if (ff == std::string_view::npos || ff + 1 >= b.size()) {
                at = b.size();
                return truncated("inside its image data, no end-of-image marker");
            }
            const std::uint8_t next = std::uint8_t(b[ff + 1]);
            if (next == 0x00 || (next >= 0xD0 && next <= 0xD7) || next == 0xFF) {
                at = ff + (next == 0xFF ? 1 : 2);
                continue;
            }
            at = ff;
            break;
        }
    }
}

Result<ImageHeader> tiff(std::string_view b, const std::string &path)
{
    const bool little = b[0] == 'I';
    auto u16 = [&](std::size_t at) { return little ? le16(b, at) : be16(b, at); };
    auto u32 = [&](std::size_t at) { return little ? le32(b, at) : be32(b, at); };
    if (b.size() < 8)
        return Error{path + ": is a TIFF cut short"};
    const std::size_t ifd = u32(4);
    if (ifd + 2 > b.size())
        return Error{path + ": is a TIFF whose first directory lies beyond its end: truncated"};
    const std::size_t entries = u16(ifd);
    if (ifd + 2 + 12 * entries > b.size())
        return Error{path + ": is a TIFF whose first directory runs past its end: truncated"};
    std::uint64_t width = 0, height = 0;
    for (std::size_t i = 0; i < entries; ++i) {
        const std::size_t e = ifd + 2 + 12 * i;
        const std::uint32_t tag = u16(e), type = u16(e + 2);
        const std::uint64_t value = type == 3 ? u16(e + 8) : type == 4 ? u32(e + 8) : 0;
        if (tag == 256)
            width = value;
        else if (tag == 257)
            height = value;
    }
    return ImageHeader{"TIFF", width, height};
}

Result<ImageHeader> pnm(std::string_view b, const std::string &path)
{
    std::size_t at = 2;
    auto number = [&]() -> std::optional<std::uint64_t> {
        while (at < b.size()) {
            if (b[at] == '#') {
                while (at < b.size() && b[at] != '\n')
                    ++at;
            } else if (std::isspace(static_cast<unsigned char>(b[at]))) {
                ++at;
            } else {
                break;
            }
        }
        std::uint64_t v = 0;
        std::size_t digits = 0;
        for (; at < b.size() && std::isdigit(static_cast<unsigned char>(b[at])) && digits < 12; ++at, ++digits)
            v = v * 10 + std::uint64_t(b[at] - '0');
        return digits ? std::optional(v) : std::nullopt;
    };
    const auto w = number();
    const auto h = number();
    if (!w || !h)
        return Error{path + ": is a PNM image without its width and height"};
    return ImageHeader{"PNM", *w, *h};
}

Result<ImageHeader> webp(std::string_view b, const std::string &path)
{
    if (b.size() < 30)
        return Error{path + ": is a WebP image cut short"};
    const std::string_view chunk = b.substr(12, 4);
    if (chunk == "VP8X")
        return ImageHeader{"WebP", std::uint64_t(le24(b, 24)) + 1, std::uint64_t(le24(b, 27)) + 1};
    if (chunk == "VP8L") {
        const std::uint32_t bits = le32(b, 21);
        return ImageHeader{"WebP", (bits & 0x3FFF) + 1u, ((bits >> 14) & 0x3FFF) + 1u};
    }
    if (chunk == "VP8 ")
        return ImageHeader{"WebP", le16(b, 26) & 0x3FFF, le16(b, 28) & 0x3FFF};
    return Error{path + ": is a WebP image of a kind CoilPilot does not read"};
}

Result<ImageHeader> sniff(std::string_view b, const std::string &path)
{
    if (b.starts_with("\x89PNG\r\n\x1a\n"))
        return png(b, path);
    if (b.size() >= 3 && b.starts_with("\xFF\xD8\xFF"))
        return jpeg(b, path);
    if (b.starts_with(std::string_view("II*\0", 4)) || b.starts_with(std::string_view("MM\0*", 4)))
        return tiff(b, path);
    if (b.size() >= 26 && b.starts_with("BM")) {
        const auto height = std::int32_t(le32(b, 22));
        return ImageHeader{"BMP", le32(b, 18), std::uint64_t(height < 0 ? -std::int64_t(height) : height)};
    }
    if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6')
        return pnm(b, path);
    if (b.size() >= 16 && b.starts_with("RIFF") && b.substr(8, 4) == "WEBP")
        return webp(b, path);
    return Error{path + ": not an image file CoilPilot reads (expected a PNG, JPEG, TIFF, BMP, PNM or WebP photo)"};
}

} // namespace

Result<ImageHeader> readImageHeader(std::string_view bytes, const std::string &path)
{
    auto header = sniff(bytes, path);
    if (!header)
        return header;
    const ImageHeader &h = header.value();
    if (h.width == 0 || h.height == 0)
        return Error{format("{}: is a {} image of {} × {} pixels: nothing to measure", path, h.formatName, h.width,
                            h.height)};
    if (h.width < kMinPhotoSidePx || h.height < kMinPhotoSidePx)
        return Error{format("{}: is a {} image of {} × {} pixels; a photo of the plate is at least {} pixels a side",
                            path, h.formatName, h.width, h.height, kMinPhotoSidePx)};
    if (h.width > kMaxPhotoPixels || h.height > kMaxPhotoPixels || h.width * h.height > kMaxPhotoPixels)
        return Error{format("{}: is a {} image of {} × {} pixels, more than the {} megapixels CoilPilot measures", path,
                            h.formatName, h.width, h.height, kMaxPhotoPixels / 1'000'000)};
    return header;
}

} // namespace coil::vision
