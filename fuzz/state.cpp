// Fuzz target state: feeds the input as an edit state's text (what every editing tool reads
// with -i) to parse_json with its default limits and the document to parse_state, which decodes
// and checks every mask (decode_mask) and paint (decode_paint) of every sublayer; scene paths
// resolve against the process's scratch folder. Checks: no crash, no undefined behaviour, no
// unbounded memory or time; a state that parses describes itself (describe_state and
// format_state decode its masks and paints again, trusting parse_state's checks), and
// serializes (state_to_json, dump_json) to text that parses again to a state serializing to the
// same bytes: the state file's layout is a fixed point after one read.
#include "state/state.hpp"

#include <string>

#include "core/json_io.hpp"
#include "fuzz.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scratch = ibr::fuzz::Scratch::get();
  auto j = ibr::parse_json(ibr::fuzz::text_of(data, size), "state.json");
  if (!j) return 0;
  auto s = ibr::parse_state(*j, "state.json", scratch.dir());
  if (!s) return 0;
  FUZZ_CHECK(!s->scenes.empty() && !s->layers.empty() && !s->views.empty());
  FUZZ_CHECK(s->active_layer < s->layers.size());
  (void)ibr::format_state(ibr::describe_state(*s));
  (void)ibr::unused_components(*s, 0, {});

  const std::string once = ibr::dump_json(ibr::state_to_json(*s, scratch.dir()));
  auto j2 = ibr::parse_json(once, "state_to_json");
  FUZZ_CHECK(j2);
  auto s2 = ibr::parse_state(*j2, "state_to_json", scratch.dir());
  FUZZ_CHECK(s2);
  FUZZ_CHECK(ibr::dump_json(ibr::state_to_json(*s2, scratch.dir())) == once);
  return 0;
}
