/* The C ABI of the ibr_oiio plugin (lib/core/oiio_plugin.cpp, a module that links
 * OpenImageIO), which image.cpp loads with dlopen the first time it meets a file that is
 * neither PNG nor EXR. C types only, so the plugin and the library need not agree on C++.
 * Strings returned stay valid until the next call on the same handle (or, for
 * ibr_oiio_last_error, the next call on the same thread). All functions are thread-safe for
 * distinct handles; none prints or throws. */
#ifndef IBR_CORE_OIIO_PLUGIN_ABI_H
#define IBR_CORE_OIIO_PLUGIN_ABI_H

#ifdef __cplusplus
extern "C" {
#endif

#define IBR_OIIO_ABI_VERSION 1

typedef struct ibr_oiio_image ibr_oiio_image; /* an open file (OIIO::ImageInput) */

/* Must return IBR_OIIO_ABI_VERSION. */
typedef int (*ibr_oiio_abi_version_fn)(void);
/* Opens a file and reads its header; max_image_mb becomes OpenImageIO's
 * "limits:imagesize_MB". Null on failure (ibr_oiio_last_error says why). */
typedef ibr_oiio_image* (*ibr_oiio_open_fn)(const char* path, long long max_image_mb);
typedef void (*ibr_oiio_close_fn)(ibr_oiio_image* image);
/* Header. type: 0 floating point, 8 uint8, 16 uint16, 1 any other integer type. */
typedef void (*ibr_oiio_header_fn)(const ibr_oiio_image* image, int* width, int* height,
                                   int* channels, int* type);
typedef const char* (*ibr_oiio_format_fn)(const ibr_oiio_image* image);
typedef const char* (*ibr_oiio_channel_name_fn)(const ibr_oiio_image* image, int channel);
/* The k-th float- or double-typed attribute (k from 0 while it returns 1): its name and its
 * values flattened (*count of them). */
typedef int (*ibr_oiio_attribute_fn)(const ibr_oiio_image* image, int k, const char** name,
                                     const double** values, int* count);
/* Reads channels [begin, end) of the first subimage as float, OpenImageIO's conversion
 * (integers normalized to [0,1]), into out (width * height * (end - begin) floats).
 * 1 on success, 0 on failure. */
typedef int (*ibr_oiio_read_fn)(ibr_oiio_image* image, int begin, int end, float* out);
/* The last error of this thread, one line or several. */
typedef const char* (*ibr_oiio_last_error_fn)(void);
/* Writes float pixels (interleaved, top-down) to path in the format its extension names,
 * as OpenImageIO's type for bits (8, 16 or 32 = float). For test fixtures of other formats
 * (JPEG, TIFF); ibr's own outputs never come here. 1 on success. */
typedef int (*ibr_oiio_write_fn)(const char* path, int width, int height, int channels,
                                 const float* pixels, int bits);

#ifdef __cplusplus
}
#endif

#endif /* IBR_CORE_OIIO_PLUGIN_ABI_H */
