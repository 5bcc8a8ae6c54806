#pragma once
// Results files are written whole or not at all: into a temporary file in the same directory,
// flushed, then renamed over the target.

#include <string>

namespace lama {

// Writes `contents` to `path` atomically. Throws InputError (located at the path) when the
// directory cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace lama
