#pragma once
// Shared by the libFuzzer targets (docs/reliability.md): a scratch folder per process holding the
// fixture images the fuzzed YAML files may name, and a helper that writes one input to a file
// (the loaders read files, as ctxsar's commands do).

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace ctxsar::fuzz {

/// A folder unique to this process under the system's temp folder, created on first use and
/// filled with copies of the listed fixture files (relative to tests/data); removed when the
/// fuzzer exits normally (a crash leaves it, beside the crash's input).
inline const std::filesystem::path& scratchDir() {
  struct Folder {
    std::filesystem::path path;
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder dir{[] {
    auto d = std::filesystem::temp_directory_path() / ("ctxsar_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    const std::filesystem::path data = CTXSAR_TEST_DATA_DIR;
    for (const char* f :
         {"maps/tiny.pgm", "maps/tiny_mobility.pgm", "maps/tiny_victims.pgm", "maps/alpha.png",
          "maps/small_layer.pgm", "maps/truncated.pgm", "maps/not_an_image.txt",
          "maps/apriori_tiny.yaml", "maps/tiny.yaml", "worlds/small/walls.pgm",
          "worlds/small/height.pgm", "worlds/small/roughness.pgm", "worlds/small/holes.pgm"})
      std::filesystem::copy_file(data / f, d / std::filesystem::path(f).filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    return d;
  }()};
  return dir.path;
}

/// Writes the input to scratchDir()/name and returns the path.
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data,
                                        std::size_t size) {
  auto p = scratchDir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

}  // namespace ctxsar::fuzz
