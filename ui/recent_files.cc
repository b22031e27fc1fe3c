#include "ui/recent_files.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"

namespace panopose::ui {
namespace fs = std::filesystem;

fs::path DefaultConfigDir() {
  if (const char* e = std::getenv("PANOPOSE_CONFIG_DIR"); e && *e) return fs::path(e);
  if (const char* e = std::getenv("XDG_CONFIG_HOME"); e && *e) return fs::path(e) / "panopose";
  if (const char* e = std::getenv("HOME"); e && *e) return fs::path(e) / ".config" / "panopose";
  return {};
}

void AddRecentFile(std::vector<fs::path>* list, const fs::path& file) {
  std::error_code ec;
  fs::path abs = fs::absolute(file, ec).lexically_normal();
  if (ec) abs = file;
  list->erase(std::remove(list->begin(), list->end(), abs), list->end());
  list->insert(list->begin(), abs);
  if (list->size() > static_cast<size_t>(kMaxRecentFiles)) list->resize(kMaxRecentFiles);
}

std::vector<fs::path> LoadRecentFiles(const fs::path& config_dir) {
  std::vector<fs::path> out;
  if (config_dir.empty()) return out;
  std::ifstream in(config_dir / "recent.json");
  if (!in) return out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& f : j.at("recent"))
      if (f.is_string() && out.size() < static_cast<size_t>(kMaxRecentFiles))
        out.emplace_back(f.get<std::string>());
  } catch (const std::exception&) {
    out.clear();
  }
  return out;
}

void SaveRecentFiles(const fs::path& config_dir, const std::vector<fs::path>& list) {
  if (config_dir.empty()) return;
  nlohmann::json j;
  j["recent"] = nlohmann::json::array();
  for (const auto& f : list) j["recent"].push_back(f.generic_string());
  try {
    fs::create_directories(config_dir);
    AtomicWriteOptions opt;
    opt.keep_backup = false;
    WriteFileAtomic(config_dir / "recent.json", j.dump(2) + "\n", opt);
  } catch (const std::exception&) {
  }
}

}  // namespace panopose::ui
