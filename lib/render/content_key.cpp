// render/content_key.hpp. Each key hashes a tag naming what it keys, so keys of different
// kinds never meet.
#include "render/content_key.hpp"

namespace ibr {
namespace {

void hash_camera(Xxh64& h, const Camera& c) {
  const double v[12] = {c.eyep.x,  c.eyep.y,  c.eyep.z,  c.P[0][0], c.P[0][1], c.P[0][2],
                        c.P[1][0], c.P[1][1], c.P[1][2], c.P[2][0], c.P[2][1], c.P[2][2]};
  const std::int32_t size[2] = {c.width, c.height};
  h.update(v, sizeof v);
  h.update(size, sizeof size);
}

void hash_tag(Xxh64& h, std::string_view tag) {
  h.update(tag.data(), tag.size() + 1);  // with its terminating zero
}

void hash_image(Xxh64& h, const Image& im) {
  const std::int32_t size[3] = {im.width, im.height, im.channels};
  h.update(size, sizeof size);
  h.update(im.pixels.data(), im.pixels.size() * sizeof(float));
}

}  // namespace

std::string_view cache_code_version() {
  return IBR_CACHE_CODE;
}

std::uint64_t component_key(const SceneFingerprint& scene, std::size_t k) {
  Xxh64 h;
  hash_tag(h, "ibr component 1");
  for (const auto& [field, hash] : scene.fields) {
    hash_tag(h, field);
    hash_tag(h, hash);
  }
  const ComponentFingerprint& fp = scene.components[k];
  hash_tag(h, fp.name);
  for (const auto& [field, hash] : fp.fields) {
    hash_tag(h, field);
    hash_tag(h, hash);
  }
  hash_tag(h, fp.color);
  hash_tag(h, fp.depth);
  return h.digest();
}

void key_item(DrawItem& item, std::uint64_t component, bool as_loaded) {
  if (!item.geometry_key) {
    Xxh64 h;
    hash_tag(h, "ibr geometry 1");
    if (component) {
      h.update(&component, sizeof component);
    } else {
      hash_image(h, item.data->disparity);
    }
    hash_camera(h, item.info->camera);  // as drawn (in the key above too, where there is one)
    const DepthUncertainty& u = item.info->uncertainty;  // the skin test's tolerance
    const double model[4] = {u.a, u.b, u.c, u.step};
    h.update(model, sizeof model);
    const std::uint8_t has_mask = item.mask ? 1 : 0;
    h.update(&has_mask, 1);
    if (item.mask) h.update(item.mask->data(), item.mask->size());
    item.geometry_key = h.digest();
  }
  if (!item.color_key) {
    Xxh64 h;
    hash_tag(h, "ibr colors 1");
    if (component && as_loaded && !item.color) {
      h.update(&component, sizeof component);
    } else {
      hash_image(h, item.colors());
    }
    item.color_key = h.digest();
  }
}

std::uint64_t topology_key(const DrawItem& item, double threshold, bool merge, int split,
                           std::string_view code) {
  Xxh64 h;
  hash_tag(h, "ibr topology 2");
  hash_tag(h, code);
  h.update(&item.geometry_key, sizeof item.geometry_key);
  const std::int32_t args[2] = {merge ? 1 : 0, split};
  h.update(&threshold, sizeof threshold);
  h.update(args, sizeof args);
  return h.digest();
}

std::uint64_t cover_key(std::uint64_t topology_a, std::uint64_t topology_b, std::string_view code) {
  Xxh64 h;
  hash_tag(h, "ibr cover 2");
  hash_tag(h, code);
  h.update(&topology_a, sizeof topology_a);
  h.update(&topology_b, sizeof topology_b);
  return h.digest();
}

}  // namespace ibr
