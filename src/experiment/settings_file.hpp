#pragma once
// The settings file of an output folder (campaign.json, sweep.json), private to the experiment
// library: written on first use; on a resume every setting must be the same, so that one folder
// never mixes runs of two experiments.
#include <ctxsar/core/error.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace ctxsar::experiment {

/// Writes `want` to `file` if it does not exist; otherwise throws InputError naming the first key
/// of `want` whose value differs. `what` names the folder's content in the message ("an
/// experiment", "a sweep"); `defaults` holds the values of keys an older file may lack. `record`
/// (an object) is written beside `want` when the file is created and never compared: what the
/// first run recorded, such as its provenance.
inline void checkOrWriteSettingsFile(const std::filesystem::path& file, const nlohmann::json& want,
                                     const std::string& what,
                                     const nlohmann::json& defaults = nlohmann::json::object(),
                                     const nlohmann::json& record = nlohmann::json::object()) {
  if (std::filesystem::exists(file)) {
    std::ifstream in(file);
    nlohmann::json have;
    try {
      have = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(file.string(), 0, std::string("not JSON: ") + e.what());
    }
    for (const auto& [key, value] : defaults.items())
      if (!have.contains(key)) have[key] = value;
    for (const auto& [key, value] : want.items()) {
      if (key == "model_version" && have[key] != value) {
        throw InputError(file.string(), 0,
                         "this folder holds " + what + " of model version " + have[key].dump() +
                             ", whose missions measured another simulator or robot model than " +
                             "this ctxsar's (version " + value.dump() +
                             ", docs/experiments.md): use another --out");
      }
      if (!have.contains(key) || have[key] != value) {
        throw InputError(file.string(), 0,
                         "this folder holds " + what + " with " + key + " = " +
                             (have.contains(key) ? have[key].dump() : std::string("(none)")) +
                             ", not " + value.dump() +
                             ": use another --out, or the same settings to resume");
      }
    }
    return;
  }
  nlohmann::json all = want;
  for (const auto& [key, value] : record.items()) all[key] = value;
  std::ofstream out(file);
  out << all.dump(2) << "\n";
  if (!out) throw InputError(file.string(), 0, "cannot write");
}

}  // namespace ctxsar::experiment
