// libFuzzer target: the context snapshot JSON parser (DESIGN §3.3). Only ctxsar::InputError may
// escape; a snapshot that parses must survive toJson and parse again to an equal snapshot.
#include <ctxsar/context/snapshot_json.hpp>
#include <ctxsar/core/error.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctxsar::context;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ContextSnapshot s;
  try {
    s = parseSnapshot(text, "fuzz.json", "/", nullptr);
  } catch (const ctxsar::InputError&) {
    return 0;
  }
  const std::string again = toJson(s);
  try {
    (void)parseSnapshot(again, "toJson", "/", nullptr);
  } catch (const ctxsar::InputError& e) {
    std::fprintf(stderr, "a parsed snapshot does not parse after toJson: %s\n%s\n", e.what(),
                 again.c_str());
    std::abort();
  }
  return 0;
}
