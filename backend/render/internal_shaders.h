#pragma once
/** @file The GLSL sources of shaders/, compiled into the library (internal). */

#include <optional>
#include <string_view>

namespace tandem::render::shaders {

/**
 * The text of shaders/<file_name> (e.g. "phong.frag"), or nullopt if it was not embedded.
 * Generated at build time by tandem_embed_files() (cmake/EmbedFiles.cmake).
 */
std::optional<std::string_view> EmbeddedFile(std::string_view file_name);

}  // namespace tandem::render::shaders
