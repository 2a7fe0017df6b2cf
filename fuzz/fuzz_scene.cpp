// fuzz_scene: a scene file as text -> read_scene_string (toml++ parse, schema reader, validation,
// including the trace CSVs and masks the scene names: they resolve beside scenes/fuzz.toml, so those in
// scenes/data and tests/data are found). A scene that reads must write and read back, equal.
// InputError is the documented answer to bad input; anything else escaping, or a crash, is a finding.
#include "fuzz_common.h"
#include "scene/scene_io.h"

#include <cstdint>
#include <string>
#include <string_view>

#ifndef TUBULE_FUZZ_SCENE_SOURCE
#define TUBULE_FUZZ_SCENE_SOURCE "fuzz.toml"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string_view source = TUBULE_FUZZ_SCENE_SOURCE;
  tubule::SceneReadResult first;
  try {
    first = tubule::read_scene_string(text, source);
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
    return 0;
  }
  const std::string written = tubule::write_scene_string(first.scene);
  tubule::SceneReadResult second;
  try {
    second = tubule::read_scene_string(written, source);
  } catch (const tubule::InputError& e) {
    tubule::fuzz::fail("a scene that reads does not read back after write_scene_string:\n" + std::string(e.what()) +
                       "\n--- written ---\n" + written);
  }
  if (!(second.scene == first.scene))
    tubule::fuzz::fail("read(write(scene)) != scene\n--- written ---\n" + written + "\n--- written again ---\n" +
                       tubule::write_scene_string(second.scene));
  return 0;
}
