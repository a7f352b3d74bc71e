// The ibr_oiio plugin: OpenImageIO behind the small C ABI of oiio_plugin_abi.h, built as a
// module (lib/CMakeLists.txt) that only it links against OpenImageIO, so the ~260 shared
// libraries OpenImageIO pulls in are loaded only by a process that meets an image that is
// neither PNG nor EXR (JPEG, TIFF, HDR, ... as selections, depth or color inputs).
// Contract: reading (and a write for test fixtures); no exception leaves an exported
// function; errors are kept per thread for ibr_oiio_last_error; nothing is printed here
// (image.cpp points stderr away while a codec runs, as codecs may print).
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "core/oiio_plugin_abi.h"

namespace OIIO = OIIO_NAMESPACE;

struct ibr_oiio_image {
  std::unique_ptr<OIIO::ImageInput> in;
  std::string format;
  struct Attribute {
    std::string name;
    std::vector<double> values;
  };
  std::vector<Attribute> attributes;
};

namespace {

thread_local std::string t_error;

void set_error(std::string e) {
  t_error = e.empty() ? "unknown OpenImageIO error" : std::move(e);
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) int ibr_oiio_abi_version() {
  return IBR_OIIO_ABI_VERSION;
}

__attribute__((visibility("default"))) const char* ibr_oiio_last_error() {
  return t_error.c_str();
}

__attribute__((visibility("default"))) ibr_oiio_image* ibr_oiio_open(const char* path,
                                                                     long long max_image_mb) {
  try {
    OIIO::attribute("limits:imagesize_MB", int(std::min<long long>(max_image_mb, 1 << 30)));
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
      set_error(OIIO::geterror());
      return nullptr;
    }
    auto image = std::make_unique<ibr_oiio_image>();
    image->format = in->format_name();
    for (const auto& p : in->spec().extra_attribs) {
      OIIO::TypeDesc t = p.type();
      if (t.basetype != OIIO::TypeDesc::FLOAT && t.basetype != OIIO::TypeDesc::DOUBLE) continue;
      std::size_t n = t.basevalues() * static_cast<std::size_t>(p.nvalues());
      ibr_oiio_image::Attribute a{p.name().string(), std::vector<double>(n)};
      for (std::size_t k = 0; k < n; ++k) {
        a.values[k] = t.basetype == OIIO::TypeDesc::FLOAT ? static_cast<const float*>(p.data())[k]
                                                          : static_cast<const double*>(p.data())[k];
      }
      image->attributes.push_back(std::move(a));
    }
    image->in = std::move(in);
    return image.release();
  } catch (const std::exception& e) {
    set_error(e.what());
  } catch (...) {
    set_error("unknown error");
  }
  return nullptr;
}

__attribute__((visibility("default"))) void ibr_oiio_close(ibr_oiio_image* image) {
  try {
    if (image && image->in) image->in->close();
  } catch (...) {
  }
  delete image;
}

__attribute__((visibility("default"))) void ibr_oiio_header(const ibr_oiio_image* image, int* width,
                                                            int* height, int* channels, int* type) {
  const OIIO::ImageSpec& spec = image->in->spec();
  *width = spec.width;
  *height = spec.height;
  *channels = spec.nchannels;
  if (spec.format.is_floating_point()) {
    *type = 0;
  } else if (spec.format == OIIO::TypeDesc::UINT8) {
    *type = 8;
  } else if (spec.format == OIIO::TypeDesc::UINT16) {
    *type = 16;
  } else {
    *type = 1;
  }
}

__attribute__((visibility("default"))) const char* ibr_oiio_format(const ibr_oiio_image* image) {
  return image->format.c_str();
}

__attribute__((visibility("default"))) const char* ibr_oiio_channel_name(
    const ibr_oiio_image* image, int channel) {
  const auto& names = image->in->spec().channelnames;
  if (channel < 0 || channel >= static_cast<int>(names.size())) return "";
  return names[channel].c_str();
}

__attribute__((visibility("default"))) int ibr_oiio_attribute(const ibr_oiio_image* image, int k,
                                                              const char** name,
                                                              const double** values, int* count) {
  if (k < 0 || k >= static_cast<int>(image->attributes.size())) return 0;
  const auto& a = image->attributes[k];
  *name = a.name.c_str();
  *values = a.values.data();
  *count = static_cast<int>(a.values.size());
  return 1;
}

__attribute__((visibility("default"))) int ibr_oiio_read(ibr_oiio_image* image, int begin, int end,
                                                         float* out) {
  try {
    if (!image->in->read_image(0, 0, begin, end, OIIO::TypeDesc::FLOAT, out)) {
      set_error(image->in->geterror());
      return 0;
    }
    return 1;
  } catch (const std::exception& e) {
    set_error(e.what());
  } catch (...) {
    set_error("unknown error");
  }
  return 0;
}

__attribute__((visibility("default"))) int ibr_oiio_write(const char* path, int width, int height,
                                                          int channels, const float* pixels,
                                                          int bits) {
  try {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
      set_error(OIIO::geterror());
      return 0;
    }
    OIIO::TypeDesc type = bits == 8    ? OIIO::TypeDesc::UINT8
                          : bits == 16 ? OIIO::TypeDesc::UINT16
                                       : OIIO::TypeDesc::FLOAT;
    OIIO::ImageSpec spec(width, height, channels, type);
    bool ok = out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, pixels);
    ok = out->close() && ok;
    if (!ok) set_error(out->geterror());
    return ok ? 1 : 0;
  } catch (const std::exception& e) {
    set_error(e.what());
  } catch (...) {
    set_error("unknown error");
  }
  return 0;
}

}  // extern "C"
