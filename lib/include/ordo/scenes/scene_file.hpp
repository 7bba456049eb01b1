// SPDX-License-Identifier: BSD-3-Clause
// Scene files: a particle scene in TOML (format in docs/scenes.md): optional builders (rope,
// cloth, membrane, softbody, with the --param parameters), explicit particles and springs,
// gravity, drag and the end time; or a grain scene: [[grain]] entries and [[grain_lattice]]
// blocks, [[plane]] boundaries and a [contact] law. Every error is one line "file:line:column:
// message".
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "ordo/problems/problem.hpp"
#include "ordo/scenes/grains.hpp"
#include "ordo/scenes/scene.hpp"

namespace ordo {

/// @brief Limits of a scene file, checked before the work they bound (docs/scenes.md, "Limits").
/// The defaults are the tool's; a caller with less memory or time (a fuzzer) may lower them.
struct SceneLimits {
  /// Largest file, checked before it is read (and on the text given to parse_scene()).
  std::size_t max_bytes = 64u << 20;
  /// Deepest nesting of arrays, inline tables and dotted-key or header levels together,
  /// checked by a scan of the text before the TOML parser (which recurses) sees it.
  int max_depth = 32;
  /// Most particles, checked before each builder builds (its count predicted from N) and at
  /// each [[particle]].
  Index max_particles = 10'000'000;
  /// Most springs, checked after each builder and at each [[spring]].
  Index max_springs = 60'000'000;
  /// Largest magnitude of a position, velocity or offset component: squared distances of
  /// positions stay finite (2 x 1e150 squared is 4e300 < 1.8e308).
  Real max_coordinate = 1e150;
};

/// @brief The contents of a scene file.
struct SceneFile {
  std::string name;  ///< the file's `name`, else the file name without directory and extension
  Scene scene;       ///< the mass-spring scene (empty for a grain file)
  Real t_end = 1;
  /// A grain file's scene (a file with [[grain]], [[grain_lattice]], [[plane]] or [contact]);
  /// then scene is empty.
  std::optional<GrainScene> grains;  ///< the file's `t_end`; the interval is [0, t_end]
};

/// @brief Parses a scene from TOML text.
/// @param[in] text the TOML document
/// @param[in] source_name the name used in messages (normally the file's path) and, without
///            directory and extension, the default scene name
/// @throws InputError "source_name:line:column: message" for any defect (syntax, unknown key,
///         wrong type, bad value, a spring naming a missing particle, a limit of SceneLimits
///         exceeded, ...)
SceneFile parse_scene(std::string_view text, const std::string& source_name,
                      const SceneLimits& limits = {});

/// @brief Reads and parses a scene file.
/// @throws InputError "path: ..." when path is not a regular file (a directory or a FIFO is
///         rejected without opening it, so that nothing blocks), is larger than
///         SceneLimits::max_bytes or cannot be read; else as parse_scene().
SceneFile read_scene_file(const std::string& path, const SceneLimits& limits = {});

/// @brief A scene file as a Problem (see make_scene_problem(), or make_grain_problem() for a
/// grain file); params holds "drag".
/// @throws InputError as read_scene_file().
Problem load_scene_file(const std::string& path);

}  // namespace ordo
