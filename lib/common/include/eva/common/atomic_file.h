// Writing result files without leaving partial output or destroying a user's
// files.
//
// Results are written to a temporary file beside the target and renamed into
// place only when everything was written, so a failure never leaves a
// truncated result. An existing file is replaced only when `overwrite` is true;
// otherwise eva::Error is thrown before anything is written.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace eva {

// Throws eva::Error when `path` exists and `overwrite` is false, or when its
// folder does not exist or cannot be written.
void CheckOutputPath(const std::string& path, bool overwrite);

// For a command that writes `file_names` into the folder `dir`: throws
// eva::Error when `dir` exists but is not a folder, when it would have to be
// created inside a folder that does not exist or is not writable, or when one
// of the files exists and `overwrite` is false. Creates nothing: call
// CreateOutputDirectory once the work has succeeded.
void CheckOutputDirectory(const std::string& dir, const std::vector<std::string>& file_names,
                          bool overwrite);
void CreateOutputDirectory(const std::string& dir);

// Calls `write(temporary_path)`, which must create the file there (and may
// throw), then renames it to `path`. On any failure the temporary file is
// removed and eva::Error is thrown.
void WriteFileAtomically(const std::string& path, bool overwrite,
                         const std::function<void(const std::string& temporary_path)>& write);

// The same for bytes already in memory.
void WriteFileAtomically(const std::string& path, bool overwrite, const std::string& bytes);

}  // namespace eva
