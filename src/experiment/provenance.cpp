// Provenance of a result: the build and the SHA-256 of every file read (provenance.hpp).

#include <ctxsar/experiment/provenance.hpp>

#include <ctxsar/core/error.hpp>

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>

namespace ctxsar::experiment {

namespace fs = std::filesystem;

std::string sha256File(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot read the file to hash it");
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(),
                                                                    EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw RuntimeError("sha256File: OpenSSL could not start a SHA-256 digest");
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    if (in.gcount() > 0 &&
        EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<std::size_t>(in.gcount())) != 1)
      throw RuntimeError("sha256File: OpenSSL's SHA-256 update failed");
  }
  if (in.bad()) throw InputError(file.string(), 0, "read error while hashing the file");
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  if (EVP_DigestFinal_ex(ctx.get(), md.data(), &n) != 1)
    throw RuntimeError("sha256File: OpenSSL's SHA-256 final step failed");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * n);
  for (unsigned int i = 0; i < n; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 0xf];
  }
  return hex;
}

std::vector<fs::path> worldFiles(const fs::path& world_dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(world_dir)) return files;
  for (const auto& e : fs::directory_iterator(world_dir)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

nlohmann::json provenanceJson(const BuildInfo& build, const std::vector<fs::path>& files) {
  nlohmann::json hashes = nlohmann::json::object();
  for (const fs::path& f : files) hashes[f.lexically_normal().string()] = sha256File(f);
  return {{"version", build.version},
          {"commit", build.commit},
          {"tree_modified", build.tree_modified},
          {"build_type", build.build_type},
          {"compiler", build.compiler},
          {"cxx_flags", build.cxx_flags},
          {"files", hashes}};
}

}  // namespace ctxsar::experiment
