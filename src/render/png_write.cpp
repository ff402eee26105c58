// libpng glue. libpng reports errors by longjmp, so every setjmp lives in a small function whose
// locals are all trivially destructible; the C++ exception is thrown only after control is back here.
#include "render/png_write.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/files.h"

namespace pv {

namespace {

struct PngError {
    char message[256] = "unknown libpng error";
};

void onError(png_structp png, png_const_charp msg) {
    auto* e = static_cast<PngError*>(png_get_error_ptr(png));
    std::snprintf(e->message, sizeof e->message, "%s", msg ? msg : "unknown libpng error");
    png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}  // library code never prints; warnings are harmless here

// Returns false if libpng raised an error (message in the error struct).
bool encode(png_structp png, png_infop info, std::FILE* file, int width, int height, const std::uint8_t* rgba) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, file);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) png_write_row(png, rgba + std::size_t(y) * std::size_t(width) * 4);
    png_write_end(png, nullptr);
    return true;
}

// Reads the header and sets transforms so every input comes out as 8-bit RGBA.
bool decodeHeader(png_structp png, png_infop info, std::FILE* file, png_uint_32* width, png_uint_32* height,
                  int* passes) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, file);
    png_read_info(png, info);
    const int colorType = png_get_color_type(png, info);
    png_set_expand(png);  // palette -> RGB, gray < 8 bit -> 8 bit, tRNS -> alpha
    png_set_strip_16(png);
    if (colorType == PNG_COLOR_TYPE_GRAY || colorType == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (!(colorType & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    *passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    *width = png_get_image_width(png, info);
    *height = png_get_image_height(png, info);
    if (png_get_rowbytes(png, info) != std::size_t(*width) * 4) png_error(png, "unexpected row layout after RGBA8 transforms");
    return true;
}

bool decodeRows(png_structp png, png_infop info, int passes, png_uint_32 width, png_uint_32 height,
                std::uint8_t* rgba) {
    if (setjmp(png_jmpbuf(png))) return false;
    for (int p = 0; p < passes; ++p)
        for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, rgba + std::size_t(y) * width * 4, nullptr);
    png_read_end(png, info);
    return true;
}

// Frees the libpng structs on every exit path, including a bad_alloc from our own buffers.
struct WriteStructs {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~WriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};
struct ReadStructs {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

}  // namespace

void writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
    if (width < 1 || height < 1)
        throw Error("cannot write '" + path + "': image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is empty");
    const std::size_t need = std::size_t(width) * std::size_t(height) * 4;
    if (rgba.size() != need)
        throw Error("cannot write '" + path + "': " + std::to_string(rgba.size()) + " bytes of pixels but " +
                    std::to_string(width) + "x" + std::to_string(height) + " RGBA needs " + std::to_string(need));

    AtomicFile out(path);
    PngError err;
    WriteStructs s;
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, onError, onWarning);
    s.info = s.png ? png_create_info_struct(s.png) : nullptr;
    if (!s.info) throw Error("cannot write '" + path + "': libpng: out of memory");
    if (!encode(s.png, s.info, out.file(), width, height, rgba.data()))
        throw Error("cannot write '" + path + "': libpng: " + err.message);
    out.commit();
}

std::vector<std::uint8_t> readPng(const std::string& path, int& width, int& height) {
    struct Closer {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    // Under the input policy (core/files.h): a FIFO or a device is refused before it could block or run forever.
    const InputFd fd(path);
    std::unique_ptr<std::FILE, Closer> file(::fdopen(::dup(fd.get()), "rb"));
    if (!file) throw Error("cannot open '" + path + "': " + std::strerror(errno));
    png_byte sig[8] = {};
    if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
        throw Error("'" + path + "' is not a PNG file");
    std::rewind(file.get());

    PngError err;
    ReadStructs s;
    s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, onError, onWarning);
    s.info = s.png ? png_create_info_struct(s.png) : nullptr;
    if (!s.info) throw Error("cannot read '" + path + "': libpng: out of memory");
    png_uint_32 w = 0, h = 0;
    int passes = 1;
    if (!decodeHeader(s.png, s.info, file.get(), &w, &h, &passes))
        throw Error("cannot read '" + path + "': libpng: " + err.message);
    // libpng allows a million pixels a side: a header may claim terabytes.
    if (double(w) * double(h) * 4 > double(availableMemoryBytes()))
        throw Error("cannot read '" + path + "': its " + std::to_string(w) + "x" + std::to_string(h) +
                    " pixels need more memory than this machine has available");
    std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4);
    if (!decodeRows(s.png, s.info, passes, w, h, rgba.data()))
        throw Error("cannot read '" + path + "': libpng: " + err.message);
    width = int(w);
    height = int(h);
    return rgba;
}

}  // namespace pv
