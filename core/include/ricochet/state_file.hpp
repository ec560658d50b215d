#pragma once
// The compressed XML state file: load, save (atomically), and the plain XML/gzip helpers under them.
#include "ricochet/system.hpp"

#include <memory>
#include <string>

namespace ricochet {

/// Reads a whole file, inflating it if it is gzip-compressed. Throws InputError naming the file.
std::string readMaybeCompressed(const std::string& path);
/// Writes `bytes` to `path` through a temporary file in the same folder, flushed and renamed over the
/// target, so an existing good file is never left torn. gzip-compresses if `path` ends in ".gz".
void writeAtomically(const std::string& path, const std::string& bytes);

ptree parseXml(const std::string& text, const std::string& path);
std::string formatXml(const ptree& tree);

std::unique_ptr<System> loadState(const std::string& path);
std::unique_ptr<System> stateFromTree(const ptree& tree, const std::string& path);
ptree stateToTree(const System& system);
void saveState(const System& system, const std::string& path);

/// Creates a plugin of `kind` from an element <Kind type="...">.
void addPluginFromTree(System& system, const std::string& kind, const ptree& element, const std::string& where);

}  // namespace ricochet
