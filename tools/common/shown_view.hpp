// What the display-space editing tools (ibr-cut, ibr-paint, ibr-relight) start from: the
// workspace (-s, -i), the display view (--view), its draw list and one render of it with the
// z-buffer (edit/classify.hpp: render_view), timed for --stats.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "common/context.hpp"
#include "core/timer.hpp"
#include "edit/classify.hpp"
#include "edit/view_ops.hpp"
#include "state/workspace.hpp"

namespace ibr::tool {

using ibr::ms_since;  // core/timer.hpp

struct ShownView {
  RenderContext ctx{context_options()};  // the tool's (--threads, --gl)
  Workspace work;
  const DisplayView* view = nullptr;  // in work.state, or from_ref
  DisplayView from_ref;               // the view of --from-ref
  DrawList list;                      // points into work
  RenderResult shown;                 // colors the user sees, and the z-buffer
  double ms_load = 0, ms_render = 0;
};

// Heap-allocated: the draw list points into the workspace, which must not move. The draw list
// and the z-buffer are those of the references --references auto chooses for the view (what
// every edit classifies against, so a state never depends on --references); with another
// `references`, the colors shown (and followed by the scissors) are drawn by that choice. With
// `from_ref` (not empty) the view is that reference's own (reference_view); without `draw`,
// nothing is rendered (`shown` stays empty).
inline Result<std::unique_ptr<ShownView>> open_and_render(
    const std::string& scene_path, const std::string& state_path, const std::string& view,
    const ReferenceChoice& references, const std::string& from_ref = {}, bool draw = true) {
  auto t0 = std::chrono::steady_clock::now();
  auto s = std::make_unique<ShownView>();
  IBR_TRY(work, open_workspace(scene_path, state_path));
  s->work = std::move(work);
  if (from_ref.empty()) {
    IBR_TRY(v, find_view_by(s->work.state, view));
    s->view = v;
  } else {
    IBR_TRY(v, reference_view(s->work.scenes, s->work.state, from_ref));
    s->from_ref = std::move(v);
    s->view = &s->from_ref;
  }
  const DisplayView* v = s->view;
  const DrawSelection best{v->camera, {}};
  IBR_TRY(list, load_draw_list(s->ctx.pool(), s->work.scenes, s->work.state, {}, &best));
  s->list = std::move(list);
  s->ms_load = ms_since(t0);
  if (!draw) return s;
  t0 = std::chrono::steady_clock::now();
  IBR_TRY(shown, render_view(s->ctx, s->work.state, s->list, v->camera));
  s->shown = std::move(shown);
  if (references.kind != ReferenceChoice::Kind::kAuto) {
    const DrawSelection chosen{v->camera, references};
    IBR_TRY(other, load_draw_list(s->ctx.pool(), s->work.scenes, s->work.state, {}, &chosen));
    IBR_TRY(colors, render_view(s->ctx, s->work.state, other, v->camera));
    s->shown.color = std::move(colors.color);
  }
  s->ms_render = ms_since(t0);
  return s;
}

}  // namespace ibr::tool
