// SPDX-License-Identifier: BSD-3-Clause
// Scene files: a particle scene in TOML (format in docs/scenes.md): optional builders (rope,
// cloth, membrane, softbody, with the --param parameters), explicit particles and springs,
// gravity, drag and the end time. Every error is one line "file:line:column: message".
#pragma once

#include <string>
#include <string_view>

#include "ordo/problems/problem.hpp"
#include "ordo/scenes/scene.hpp"

namespace ordo {

/// @brief The contents of a scene file.
struct SceneFile {
  std::string name;  ///< the file's `name`, else the file name without directory and extension
  Scene scene;
  Real t_end = 1;  ///< the file's `t_end`; the interval is [0, t_end]
};

/// @brief Parses a scene from TOML text.
/// @param[in] text the TOML document
/// @param[in] source_name the name used in messages (normally the file's path) and, without
///            directory and extension, the default scene name
/// @throws InputError "source_name:line:column: message" for any defect (syntax, unknown key,
///         wrong type, bad value, a spring naming a missing particle, ...)
SceneFile parse_scene(std::string_view text, const std::string& source_name);

/// @brief Reads and parses a scene file.
/// @throws InputError "path: cannot open" if the file cannot be read, else as parse_scene().
SceneFile read_scene_file(const std::string& path);

/// @brief A scene file as a Problem (see make_scene_problem()); params holds "drag".
/// @throws InputError as read_scene_file().
Problem load_scene_file(const std::string& path);

}  // namespace ordo
