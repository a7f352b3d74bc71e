// ibr-relight's operation (edit/relight_op.hpp): normals, the light's direction, the regions
// and the light applied to each.
#include "edit/relight_op.hpp"

#include <string>

#include "core/timer.hpp"

namespace ibr {

namespace {

std::string xy_text(const glm::dvec2& p) {
  std::string x = std::to_string(p.x), y = std::to_string(p.y);
  for (std::string* s : {&x, &y}) {
    s->erase(s->find_last_not_of('0') + 1);
    if (s->back() == '.') s->pop_back();
  }
  return x + "," + y;
}

}  // namespace

Result<RelightResult> relight_view(ThreadPool& pool, State& state, const DrawList& list,
                                   const DisplayView& view, const RenderResult& shown,
                                   const RelightRequest& request) {
  const Camera& cam = view.camera;
  RelightResult out;
  auto t0 = Clock::now();
  out.normals = normals_from_z(shown.z, cam, pool, request.normal_threshold);
  out.ms_normals = ms_since(t0);
  Light light = request.light;
  if (request.direction_from) {
    const glm::dvec2 p = *request.direction_from;
    if (!(p.x >= 0 && p.x < cam.width && p.y >= 0 && p.y < cam.height))
      return std::unexpected(outside_view_error(request.direction_from_where + " " + xy_text(p),
                                                cam.width, cam.height, view.name));
    const glm::vec3 n = out.normals.n[std::size_t(p.y) * cam.width + std::size_t(p.x)];
    if (n == glm::vec3(0.f))
      return fail(request.direction_from_where + " " + xy_text(p) + " is a hole: no surface there");
    light.direction = glm::normalize(glm::dvec3(n));
  }
  // Each stroke (or the selection) lights the pixels it touches once; strokes compound.
  t0 = Clock::now();
  std::vector<Selection> regions;
  if (request.selection) regions.push_back(*request.selection);
  for (const auto& xy : request.strokes) {
    if (auto s = check_stroke(xy, request.brush); !s)
      return fail_with(request.stroke_where, s.error());
    if (outside({cam.width, cam.height, {}}, xy)) {
      return std::unexpected(
          outside_view_error(request.stroke_where, cam.width, cam.height, view.name));
    }
    regions.push_back(
        {cam.width, cam.height, stroke_footprint(cam.width, cam.height, xy, request.brush)});
  }
  std::vector<Hits> hits;
  for (const Selection& r : regions) {
    IBR_TRY(h, classify_against(pool, state, list, view, r, request.tolerance, shown.z, true));
    hits.push_back(std::move(h));
  }
  for (std::size_t k = 0; k < regions.size(); ++k) {
    if (auto lit = apply_light(state, hits[k], list, out.normals.n, light); !lit)
      return std::unexpected(lit.error());
    out.touched_pixels += regions[k].count(), out.hits += hits[k].count;
  }
  out.ms_light = ms_since(t0);
  return out;
}

Image normals_image(const NormalMap& normals, int width, int height) {
  Image img(width, height, 3);
  for (std::size_t p = 0; p < normals.n.size(); ++p) {
    for (int c = 0; c < 3; ++c) img.pixels[3 * p + c] = normals.n[p][c];
  }
  return img;
}

}  // namespace ibr
