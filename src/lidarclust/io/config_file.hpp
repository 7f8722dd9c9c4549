#pragma once
/// Config files: YAML or JSON, read into a JSON object (the form the pipeline's settings take).

#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace lidarclust::io {

/// Reads a `.json`, `.yaml` or `.yml` config into a JSON object. YAML scalars become numbers,
/// booleans or null where they read as such, strings otherwise. Throws std::runtime_error naming
/// the file (and the line, where the parser gives one) when it is not valid, not a mapping, or
/// more than 10000 values once its YAML aliases are expanded, or nested more than 64 levels.
[[nodiscard]] nlohmann::json ReadConfigFile(const std::filesystem::path& path);
/// ReadConfigFile on text already in memory; `path` names the file in errors and its
/// extension picks the format (.json, else YAML).
[[nodiscard]] nlohmann::json ParseConfigFile(std::string_view text,
                                             const std::filesystem::path& path);

}  // namespace lidarclust::io
