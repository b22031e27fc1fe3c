// The File › Recent list, persisted as <config dir>/recent.json.
#pragma once

#include <filesystem>
#include <vector>

namespace panopose::ui {

constexpr int kMaxRecentFiles = 10;

// $PANOPOSE_CONFIG_DIR, else $XDG_CONFIG_HOME/panopose, else ~/.config/panopose
// (empty when none can be determined). Not created here.
std::filesystem::path DefaultConfigDir();

// Moves `file` (made absolute) to the front, dropping duplicates and the oldest.
void AddRecentFile(std::vector<std::filesystem::path>* list, const std::filesystem::path& file);

// Missing or unreadable files give an empty list; a failed save is ignored (the list
// is a convenience, never worth an error dialog).
std::vector<std::filesystem::path> LoadRecentFiles(const std::filesystem::path& config_dir);
void SaveRecentFiles(const std::filesystem::path& config_dir,
                     const std::vector<std::filesystem::path>& list);

}  // namespace panopose::ui
