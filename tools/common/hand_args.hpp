// ibr-layer move|scale, the hand tool (thesis §3.7, edit/layers.hpp, edit/view_ops.hpp): the
// subcommands' options, their checks and the transform they ask for.
#pragma once

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>
#include <iostream>
#include <span>
#include <string>

#include "common/tool.hpp"
#include "edit/layers.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"

namespace ibr::tool {

struct HandArgs {
  CLI::App *move = nullptr, *scale = nullptr;
  std::string translate, rotate, pivot = "centroid", about;
  double factor = 1;
  // check_usage: the parsed numbers.
  glm::dvec3 offset{0.0}, pivot_point{0.0};
  char axis = 0;  // 'x' | 'y' | 'z' with --rotate
  double degrees = 0;

  bool parsed() const { return move->parsed() || scale->parsed(); }

  void add_to(CLI::App& app) {
    move =
        app.add_subcommand("move", "hand tool: move the active layer, in the view's camera axes");
    move->add_option("--translate", translate,
                     "x,y,z in scene units (+x right, +y down, +z forward)");
    move->add_option("--rotate", rotate, "AXIS,DEG: x|y|z axis of the view's camera, degrees");
    move->add_option("--pivot", pivot,
                     "rotation center: centroid | eye | x,y,z (default centroid)");
    scale = app.add_subcommand("scale", "scale the active layer");
    scale->add_option("factor", factor, "scale factor")->required()->check(positive_finite());
    scale->add_option("--pivot", pivot,
                      "scaling center: centroid | eye (the view looks unchanged) | x,y,z (default "
                      "centroid)");
    scale->add_option("--about", about, "deprecated spelling of --pivot (eye | centroid)")
        ->check(CLI::IsMember({"eye", "centroid"}));
  }

  // Returns -1 when all is well, else the exit status (the line printed).
  int check_usage(const std::string& tool) {
    if (move->parsed() && translate.empty() && rotate.empty()) {
      return usage_error(tool, "move needs --translate and/or --rotate");
    }
    if (!about.empty()) {
      std::cerr << tool << ": warning: --about is deprecated; use --pivot\n";
      pivot = about;
    }
    if (!translate.empty()) {
      auto v = parse_numbers("--translate", translate, 3);
      if (!v) return usage_error(tool, v.error().message);
      offset = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
    }
    if (!rotate.empty()) {
      const auto comma = rotate.find(',');
      auto d =
          parse_numbers("--rotate", comma == std::string::npos ? "" : rotate.substr(comma + 1), 1);
      if (comma != 1 || (rotate[0] != 'x' && rotate[0] != 'y' && rotate[0] != 'z') || !d) {
        return usage_error(tool, "--rotate expects x|y|z,DEG, got \"" + rotate + "\"");
      }
      axis = rotate[0];
      degrees = (*d)[0];
    }
    if (pivot != "centroid" && pivot != "eye") {
      auto v = parse_numbers("--pivot", pivot, 3);
      if (!v) return usage_error(tool, "--pivot expects centroid, eye or x,y,z");
      pivot_point = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
    }
    return -1;
  }

  // The active layer's new transform factor, in display camera `cam`'s axes.
  Result<glm::dmat4> transform(std::span<const Scene> scenes, const State& state,
                               const Camera& cam) const {
    glm::dvec3 p = pivot_point;
    if ((scale->parsed() || axis) && pivot == "centroid") {
      IBR_TRY(c, layer_centroid(scenes, state, state.active_layer));
      p = c;
    }
    if (pivot == "eye") p = cam.eyep;
    if (!move->parsed()) return scaling_about(factor, p);
    glm::dmat4 m(1.0);
    if (axis) m = rotation_in_camera(cam, axis, degrees, p);
    return translation_in_camera(cam, offset) * m;
  }
};

}  // namespace ibr::tool
