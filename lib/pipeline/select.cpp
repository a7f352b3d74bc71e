// Reference selection on coarse proxies (pipeline/select.hpp; Buehler et al. 2001, MPEG TMIV
// view selection). Numbers of the method:
//   quality q = a * r: a = 1 / (1 + (angle / 20 deg)^2) for the angle at the surface point
//   between the display's ray and the reference's; r = min(1, proxy points in the cell / its
//   share at the display's resolution, (cell / 8)^2);
//   a cell is seen when the candidate's nearest depth there is within 10% of the front-most
//   depth of the cell or of one of its 8 neighbours (front_slack).
#include "pipeline/select.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "core/parallel.hpp"
#include "warp/warp.hpp"

namespace ibr {

Result<ReferenceChoice> parse_references(const std::string& text) {
  ReferenceChoice c;
  const char* expected = "expects auto, all, a count (1..4096) or component names NAME[,NAME...]";
  if (text.empty()) return fail(std::string("--references ") + expected);
  if (text == "auto") return c;
  if (text == "all") {
    c.kind = ReferenceChoice::Kind::kAll;
    return c;
  }
  if (text.find_first_not_of("0123456789") == std::string::npos) {
    int n = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (ec != std::errc() || end != text.data() + text.size() || n < 1 || n > 4096)
      return fail("--references " + text + ": " + expected);
    c.kind = ReferenceChoice::Kind::kCount;
    c.count = n;
    return c;
  }
  c.kind = ReferenceChoice::Kind::kNames;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string name = text.substr(start, comma - start);
    if (name.empty()) return fail("--references " + text + ": an empty name; " + expected);
    if (std::find(c.names.begin(), c.names.end(), name) == c.names.end())
      c.names.push_back(std::move(name));
    start = comma + 1;
  }
  return c;
}

std::string references_text(const ReferenceChoice& c) {
  switch (c.kind) {
    case ReferenceChoice::Kind::kAuto:
      return "auto";
    case ReferenceChoice::Kind::kAll:
      return "all";
    case ReferenceChoice::Kind::kCount:
      return std::to_string(c.count);
    case ReferenceChoice::Kind::kNames:
      break;
  }
  std::string s;
  for (const std::string& n : c.names) s += (s.empty() ? "" : ",") + n;
  return s;
}

int select_cell(const Camera& display) {
  return std::clamp(display.width / 40, kProxyBlock, kSelectCell);
}

std::vector<std::uint8_t> block_mask(const std::vector<std::uint8_t>& mask, int w, int h) {
  const int bw = (w + kProxyBlock - 1) / kProxyBlock, bh = (h + kProxyBlock - 1) / kProxyBlock;
  std::vector<std::uint8_t> on(std::size_t(bw) * bh, 0);
  for (int j = 0; j < h; ++j) {
    const std::uint8_t* row = mask.data() + std::size_t(j) * w;
    std::uint8_t* b = on.data() + std::size_t(j / kProxyBlock) * bw;
    for (int i = 0; i < w; ++i) {
      if (row[i]) b[i / kProxyBlock] = 1;
    }
  }
  return on;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNone = std::numeric_limits<float>::infinity();

double angle_deg(const glm::dvec3& a, const glm::dvec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (!(la > 0) || !(lb > 0)) return 180.0;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0)) * 180.0 / kPi;
}

// One candidate's proxy warped into the coarse display grid.
struct Footprint {
  std::vector<float> z;        // nearest display z per cell, kNone where nothing lands
  std::vector<float> quality;  // q of the cell (0 where nothing lands)
  std::vector<float> all_z;    // display z of every point that landed (for the look depth)
};

struct Grid {
  int cell;  // display pixels per side
  int cols, rows;
  std::size_t cells() const { return std::size_t(cols) * rows; }
};

Footprint warp_proxy(const Camera& display, const Grid& g, const SelectCandidate& cand,
                     const DepthProxy& proxy) {
  Footprint f;
  f.z.assign(g.cells(), kNone);
  f.quality.assign(g.cells(), 0.f);
  std::vector<std::uint16_t> count(g.cells(), 0);
  // The nearest point of each cell (its display position and z) and its placement: the angle
  // there is computed once per cell, at the end, from the same values.
  struct Nearest {
    double x, y, z;
    std::size_t placement;
  };
  std::vector<Nearest> nearest(g.cells());
  std::vector<glm::dvec3> eyes;
  const int bw = proxy.coarse.width, bh = proxy.coarse.height;
  for (const SelectCandidate::Placement& pl : cand.placements) {
    const std::vector<std::uint8_t>& on = pl.blocks;
    const glm::dmat4 A = warp_matrix(*cand.camera, pl.world_from_object, display);
    eyes.push_back(glm::dvec3(pl.world_from_object * glm::dvec4(cand.camera->eyep, 1.0)));
    for (int bj = 0; bj < bh; ++bj) {
      for (int bi = 0; bi < bw; ++bi) {
        const std::size_t b = std::size_t(bj) * bw + bi;
        const double d = proxy.coarse.pixels[b];
        if (!(d > 0) || (!on.empty() && !on[b])) continue;
        const double x = std::min(bi * kProxyBlock + kProxyBlock / 2, proxy.width);
        const double y = std::min(bj * kProxyBlock + kProxyBlock / 2, proxy.height);
        const Projected p = project_h(A, glm::dvec4(x, y, 1.0, d));
        if (!p.in_front) continue;
        if (!(p.x >= 0 && p.x < display.width && p.y >= 0 && p.y < display.height)) continue;
        f.all_z.push_back(float(p.z));
        const std::size_t c =
            std::size_t(int(p.y) / g.cell) * g.cols + std::size_t(int(p.x) / g.cell);
        ++count[c];
        if (p.z >= f.z[c]) continue;
        f.z[c] = float(p.z);
        nearest[c] = {p.x, p.y, p.z, eyes.size() - 1};
      }
    }
  }
  for (std::size_t c = 0; c < g.cells(); ++c) {
    if (!count[c]) continue;
    const Nearest& n = nearest[c];
    const glm::dvec3 point = display.eyep + display.ray(n.x, n.y) * n.z;
    const float angle = float(angle_deg(point - display.eyep, point - eyes[n.placement]));
    const double a = 1.0 / (1.0 + std::pow(angle / 20.0, 2.0));
    const double r =
        std::min(1.0, count[c] * double(kProxyBlock * kProxyBlock) / (g.cell * g.cell));
    f.quality[c] = float(a * r);
  }
  return f;
}

// Camera-only likeness, for choosing the first candidate to fetch: axis angle plus eye
// distance relative to the candidates' median eye distance (30 degrees per median).
std::vector<double> camera_likeness(const Camera& display, const std::vector<SelectCandidate>& cs) {
  std::vector<double> dist(cs.size()), score(cs.size());
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const glm::dmat4& t = cs[k].placements.front().world_from_object;
    dist[k] = glm::length(glm::dvec3(t * glm::dvec4(cs[k].camera->eyep, 1.0)) - display.eyep);
  }
  std::vector<double> sorted = dist;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2] > 0 ? sorted[sorted.size() / 2] : 1.0;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const glm::dmat4& t = cs[k].placements.front().world_from_object;
    const glm::dvec3 axis = glm::dvec3(t * glm::dvec4(cs[k].camera->axis(), 0.0));
    score[k] = angle_deg(display.axis(), axis) + 30.0 * dist[k] / median;
  }
  return score;
}

// Mean ray angle at 3 x 3 display points at depth `z` (180 where the candidate cannot see).
double ray_angle_prior(const Camera& display, double z, const SelectCandidate& cand) {
  double best = std::numeric_limits<double>::infinity();
  for (const SelectCandidate::Placement& pl : cand.placements) {
    const glm::dmat4 object_from_world = glm::inverse(pl.world_from_object);
    const glm::dvec3 eye = glm::dvec3(pl.world_from_object * glm::dvec4(cand.camera->eyep, 1.0));
    double sum = 0;
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        const double x = display.width * (1 + 2 * a) / 6.0, y = display.height * (1 + 2 * b) / 6.0;
        const glm::dvec3 point = display.eyep + display.ray(x, y) * z;
        const Projected p =
            project(*cand.camera, glm::dvec3(object_from_world * glm::dvec4(point, 1.0)));
        const bool seen = p.in_front && p.x >= 0 && p.x < cand.camera->width && p.y >= 0 &&
                          p.y < cand.camera->height;
        sum += seen ? angle_deg(point - display.eyep, point - eye) : 180.0;
      }
    }
    best = std::min(best, sum / 9.0);
  }
  return best;
}

// How many of the display cells `cells` a candidate's frustum holds: the cell centre's ray at
// depth zlo, zhi or their geometric mean projects into the candidate's image, in front.
std::size_t rays_seen(const Camera& display, const Grid& g, const std::vector<std::size_t>& cells,
                      double zlo, double zhi, const SelectCandidate& cand) {
  const double zs[3] = {zlo, std::sqrt(zlo * zhi), zhi};
  std::size_t n = 0;
  for (std::size_t c : cells) {
    const double x = (double(c % g.cols) + 0.5) * g.cell;
    const double y = (double(c / g.cols) + 0.5) * g.cell;
    bool in = false;
    for (const SelectCandidate::Placement& pl : cand.placements) {
      const glm::dmat4 object_from_world = glm::inverse(pl.world_from_object);
      for (double z : zs) {
        const glm::dvec3 point = display.eyep + display.ray(x, y) * z;
        const Projected p =
            project(*cand.camera, glm::dvec3(object_from_world * glm::dvec4(point, 1.0)));
        in = in || (p.in_front && p.x >= 0 && p.x < cand.camera->width && p.y >= 0 &&
                    p.y < cand.camera->height);
      }
    }
    n += in;
  }
  return n;
}

double median_of(std::vector<float> v, double fallback) {
  if (v.empty()) return fallback;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The depth a cell's front-most surface may have, one cell's slack in position: the farthest
// of the front depths of the cell and its 8 neighbours (at a silhouette, a candidate whose
// points there are the background's, one cell off, still sees the cell).
std::vector<float> front_slack(const Grid& g, const std::vector<float>& front) {
  std::vector<float> out(front.size(), kNone);
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      float far = 0;
      for (int y = std::max(0, j - 1); y <= std::min(g.rows - 1, j + 1); ++y) {
        for (int x = std::max(0, i - 1); x <= std::min(g.cols - 1, i + 1); ++x) {
          const float f = front[std::size_t(y) * g.cols + x];
          if (f != kNone) far = std::max(far, f);
        }
      }
      if (far > 0) out[std::size_t(j) * g.cols + i] = far;
    }
  }
  return out;
}

// The kSelectViews largest values added, descending (0 where fewer were added).
struct TopK {
  float q[kSelectViews] = {};
  void add(float v) {
    for (int k = 0; k < kSelectViews; ++k) {
      if (v > q[k]) std::swap(v, q[k]);
    }
  }
  float last() const { return q[kSelectViews - 1]; }
};

bool sees(const Footprint& f, const std::vector<float>& slack, std::size_t c) {
  return f.z[c] != kNone && f.z[c] <= slack[c] * 1.1f;
}

// The search of select_references on one display's grid: the candidates fetched so far, in
// fetch order, with their footprints, and the front-most display z per cell of them all.
struct Search {
  const Camera& display;
  const Grid& g;
  const std::vector<SelectCandidate>& cands;
  const ProxyFetch& fetch;
  ThreadPool& pool;
  int threads;            // the pool's size: fetches at a time
  std::size_t tail;       // cells that count: fewer are noise
  std::size_t first = 0;  // the most display-like candidate
  // The first batch's proxies, fetched together, until they are warped.
  std::vector<std::optional<Result<DepthProxy>>> early = {};
  std::vector<std::pair<double, std::size_t>> ranked = {};  // (ray_angle_prior, k), ascending
  std::vector<std::size_t> order = {};                      // the candidate of each footprint
  std::vector<Footprint> feet = {};
  std::vector<float> front = {};  // per cell: the nearest z of every footprint (kNone: none)

  // Candidate k's proxy: the first batch's, else fetched now.
  Result<DepthProxy> take(std::size_t k) { return early[k] ? std::move(*early[k]) : fetch(k); }
  void absorb_front(const Footprint& f) {
    for (std::size_t c = 0; c < g.cells(); ++c) front[c] = std::min(front[c], f.z[c]);
  }
};

// Step 1 of select_references: the first fetch, the most display-like camera, whose proxy
// gives the look depth at which the other candidates are ranked (Search::ranked).
Status fetch_first(Search& s) {
  const std::vector<double> like = camera_likeness(s.display, s.cands);
  s.first = std::size_t(std::min_element(like.begin(), like.end()) - like.begin());
  // The first batch: it and the next most display-like (fetched later in rank order anyway,
  // mostly; kept until then, or dropped).
  std::vector<std::size_t> by_like(s.cands.size());
  std::iota(by_like.begin(), by_like.end(), std::size_t(0));
  std::stable_sort(by_like.begin(), by_like.end(),
                   [&](std::size_t a, std::size_t b) { return like[a] < like[b]; });
  by_like.resize(std::min<std::size_t>(std::size_t(s.threads), s.cands.size()));
  s.early.resize(s.cands.size());
  for_each_task(s.pool, by_like.size(),
                [&](std::size_t t) { s.early[by_like[t]] = s.fetch(by_like[t]); });
  IBR_TRY(first_proxy, std::move(*s.early[s.first]));
  s.order.push_back(s.first);
  s.feet.push_back(warp_proxy(s.display, s.g, s.cands[s.first], first_proxy));
  const double look_z =
      median_of(s.feet[0].all_z, 1.0 / std::max(first_proxy.disparity_max, 1e-12));
  for (std::size_t k = 0; k < s.cands.size(); ++k) {
    if (k != s.first) s.ranked.push_back({ray_angle_prior(s.display, look_z, s.cands[k]), k});
  }
  std::sort(s.ranked.begin(), s.ranked.end());
  s.front.assign(s.g.cells(), kNone);
  s.absorb_front(s.feet[0]);
  return {};
}

// Step 2 of select_references: fetches in rank order, a batch of s.threads at a time, while
// candidates are useful (kSelectPatience in a row gain too few cells), or fewer than `want`.
Status fetch_useful(Search& s, std::size_t want) {
  const Grid& g = s.g;
  std::vector<TopK> prev(g.cells());
  int useless = 0;
  std::size_t next = 0;
  while (next < s.ranked.size() && (useless < kSelectPatience || s.feet.size() < want)) {
    const std::size_t batch = std::min<std::size_t>(std::size_t(s.threads), s.ranked.size() - next);
    std::vector<Result<DepthProxy>> got(batch, fail(""));
    for_each_task(s.pool, batch,
                  [&](std::size_t t) { got[t] = s.take(s.ranked[next + t].second); });
    for (std::size_t t = 0; t < batch; ++t) {
      if (useless >= kSelectPatience && s.feet.size() >= want) break;
      if (!got[t]) return std::unexpected(got[t].error());
      const std::size_t k = s.ranked[next + t].second;
      Footprint f = warp_proxy(s.display, g, s.cands[k], *got[t]);
      s.absorb_front(f);
      const std::vector<float> slack = front_slack(g, s.front);
      // The kSelectViews best qualities so far per cell, among the fetched that still see it.
      std::fill(prev.begin(), prev.end(), TopK{});
      for (const Footprint& e : s.feet) {
        for (std::size_t c = 0; c < g.cells(); ++c) {
          if (sees(e, slack, c)) prev[c].add(e.quality[c]);
        }
      }
      std::size_t gains = 0;
      for (std::size_t c = 0; c < g.cells(); ++c) {
        gains += sees(f, slack, c) && f.quality[c] > 2.f * prev[c].last() &&
                 f.quality[c] >= 0.5f * prev[c].q[0];
      }
      useless = gains >= s.tail ? 0 : useless + 1;
      s.order.push_back(k);
      s.feet.push_back(std::move(f));
    }
    next += batch;
  }
  return {};
}

// Step 2b of select_references: cells no fetched candidate sees: fetch, most promising first,
// candidates whose frustum holds those cells' rays somewhere in the depth range seen so far (a
// view the closest references do not cover needs farther ones), at most kSelectExtra of them.
Status fetch_unseen(Search& s) {
  const Grid& g = s.g;
  std::vector<bool> fetched(s.cands.size(), false);
  for (std::size_t k : s.order) fetched[k] = true;
  for (int extra = 0; extra < kSelectExtra; ++extra) {
    const std::vector<float> slack = front_slack(g, s.front);
    float zlo = kNone, zhi = 0;
    for (float z : s.front) {
      if (z != kNone) zlo = std::min(zlo, z), zhi = std::max(zhi, z);
    }
    if (zlo == kNone) break;
    std::vector<std::size_t> unseen;
    for (std::size_t c = 0; c < g.cells(); ++c) {
      bool seen = false;
      for (const Footprint& f : s.feet) seen = seen || sees(f, slack, c);
      if (!seen) unseen.push_back(c);
    }
    if (unseen.size() < s.tail) break;
    std::size_t best_k = s.cands.size(), best_n = 0;
    for (const auto& [prior, k] : s.ranked) {
      if (fetched[k]) continue;
      const std::size_t n = rays_seen(s.display, g, unseen, zlo, zhi, s.cands[k]);
      if (n > best_n) best_n = n, best_k = k;
    }
    if (best_n < s.tail) break;
    IBR_TRY(p, s.take(best_k));
    Footprint f = warp_proxy(s.display, g, s.cands[best_k], p);
    s.absorb_front(f);
    fetched[best_k] = true;
    s.order.push_back(best_k);
    std::size_t now_seen = 0;  // of the unseen cells (no surface there, as likely: stop)
    for (std::size_t c : unseen) now_seen += f.z[c] != kNone;
    s.feet.push_back(std::move(f));
    if (now_seen < s.tail) break;
  }
  return {};
}

// Whether `have` holds at least half of each of a cell's `target` qualities.
bool covered(const TopK& have, const TopK& target) {
  for (int k = 0; k < kSelectViews; ++k) {
    if (have.q[k] < 0.5f * target.q[k]) return false;
  }
  return true;
}

// A cell's value for its qualities `h`: their sum, each capped by the cell's `target`.
float capped_value(const TopK& h, const TopK& target) {
  float v = 0;
  for (int k = 0; k < kSelectViews; ++k) v += std::min(h.q[k], target.q[k]);
  return v;
}

// Per cell, the qualities the choice aims at: the kSelectViews best among the fetched that see
// it (`slack` as front_slack's), a second or third only where it is worth having.
std::vector<TopK> view_targets(const Grid& g, const std::vector<Footprint>& feet,
                               const std::vector<float>& slack) {
  std::vector<TopK> target(g.cells());
  for (const Footprint& f : feet) {
    for (std::size_t c = 0; c < g.cells(); ++c) {
      if (sees(f, slack, c)) target[c].add(f.quality[c]);
    }
  }
  // A second or third view is wanted only where one at least half as good as the best exists.
  for (TopK& t : target) {
    for (int k = 1; k < kSelectViews; ++k) t.q[k] = t.q[k] >= 0.5f * t.q[0] ? t.q[k] : 0.f;
  }
  return target;
}

// Step 3 of select_references: the greedy choice among the fetched (candidate indices, in the
// order chosen; never empty). Sets st.cells_seen and st.cells_covered.
std::vector<std::size_t> choose_greedy(const Search& s, const ReferenceChoice& choice,
                                       std::size_t want, SelectStats& st) {
  const Grid& g = s.g;
  const std::vector<Footprint>& feet = s.feet;
  const std::vector<float> slack = front_slack(g, s.front);
  const std::vector<TopK> target = view_targets(g, feet, slack);
  std::vector<TopK> have(g.cells());
  for (std::size_t c = 0; c < g.cells(); ++c) st.cells_seen += target[c].q[0] > 0;
  std::vector<std::size_t> chosen;
  std::vector<bool> taken(feet.size(), false);
  while (true) {
    std::size_t uncovered = 0;
    for (std::size_t c = 0; c < g.cells(); ++c) {
      uncovered += target[c].q[0] > 0 && !covered(have[c], target[c]);
    }
    const bool enough = choice.kind == ReferenceChoice::Kind::kCount
                            ? chosen.size() >= want
                            : !chosen.empty() && uncovered <= s.tail;
    if (enough) break;
    double top = 0;
    std::size_t pick = feet.size();
    for (std::size_t f = 0; f < feet.size(); ++f) {
      if (taken[f]) continue;
      double gain = 0;
      for (std::size_t c = 0; c < g.cells(); ++c) {
        if (!sees(feet[f], slack, c)) continue;
        TopK h = have[c];
        h.add(feet[f].quality[c]);
        gain += capped_value(h, target[c]) - capped_value(have[c], target[c]);
      }
      if (gain > top) top = gain, pick = f;  // ties: the earlier in rank order
    }
    if (pick == feet.size()) break;  // nothing adds anything
    taken[pick] = true;
    chosen.push_back(s.order[pick]);
    for (std::size_t c = 0; c < g.cells(); ++c) {
      if (sees(feet[pick], slack, c)) have[c].add(feet[pick].quality[c]);
    }
  }
  if (chosen.empty()) chosen.push_back(s.first);  // the display sees nothing: draw the likeliest
  for (std::size_t c = 0; c < g.cells(); ++c) {
    st.cells_covered += target[c].q[0] > 0 && covered(have[c], target[c]);
  }
  return chosen;
}

}  // namespace

Result<std::vector<std::size_t>> select_references(const Camera& display,
                                                   const std::vector<SelectCandidate>& cands,
                                                   const ReferenceChoice& choice,
                                                   const ProxyFetch& fetch, SelectStats* stats,
                                                   ThreadPool& pool) {
  SelectStats st;
  st.candidates = cands.size();
  const int cell = select_cell(display);
  const Grid g{cell, (display.width + cell - 1) / cell, (display.height + cell - 1) / cell};
  st.cells = g.cells();
  if (cands.empty()) {
    if (stats) *stats = st;
    return std::vector<std::size_t>();
  }
  const std::size_t tail = std::max<std::size_t>(2, g.cells() / 1000);
  const std::size_t want = choice.kind == ReferenceChoice::Kind::kCount ? choice.count : 1;
  Search s{display, g, cands, fetch, pool, pool.size(), tail};
  // 1. The first fetch: the most display-like camera; its proxy gives the look depth.
  IBR_CHECK(fetch_first(s));
  // 2. Fetch in rank order while candidates are useful.
  IBR_CHECK(fetch_useful(s, want));
  // 2b. Cells no fetched candidate sees: fetch candidates whose frustum holds their rays.
  IBR_CHECK(fetch_unseen(s));
  st.proxies_fetched = s.feet.size();
  // 3. Greedy choice among the fetched: a cell's value is the sum of its kSelectViews best
  // qualities among the chosen, each capped by the fetched's.
  std::vector<std::size_t> chosen = choose_greedy(s, choice, want, st);
  std::sort(chosen.begin(), chosen.end());
  st.selected = chosen.size();
  if (stats) *stats = st;
  return chosen;
}

}  // namespace ibr
