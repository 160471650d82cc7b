#include "eva/common/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "eva/common/error.h"

namespace eva {

namespace fs = std::filesystem;

void CheckOutputPath(const std::string& path, bool overwrite) {
  if (path.empty()) throw Error("output path is empty");
  const fs::path p(path);
  std::error_code ec;
  if (fs::exists(p, ec)) {
    if (fs::is_directory(p, ec)) throw Error(path + ": is a directory, expected a file path");
    if (!overwrite) throw Error(path + ": already exists (pass --force to overwrite it)");
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0) {
    throw Error(path + ": folder " + dir.string() + " is not writable");
  }
}

void CheckOutputDirectory(const std::string& dir, const std::vector<std::string>& file_names,
                          bool overwrite) {
  if (dir.empty()) throw Error("output folder is empty");
  std::error_code ec;
  const fs::path d(dir);
  if (fs::exists(d, ec)) {
    if (!fs::is_directory(d, ec)) throw Error(dir + ": exists and is not a folder");
    if (::access(d.c_str(), W_OK) != 0) throw Error(dir + ": folder is not writable");
    for (const auto& name : file_names) {
      if (fs::exists(d / name, ec) && !overwrite) {
        throw Error((d / name).string() + ": already exists (pass --force to overwrite it)");
      }
    }
    return;
  }
  fs::path parent = d.parent_path();
  if (parent.empty()) parent = ".";
  while (!parent.empty() && !fs::exists(parent, ec)) parent = parent.parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec) || ::access(parent.c_str(), W_OK) != 0) {
    throw Error(dir + ": cannot create the folder (" + parent.string() +
                " is not a writable folder)");
  }
}

void CreateOutputDirectory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the folder: " + ec.message());
}

void WriteFileAtomically(const std::string& path, bool overwrite,
                         const std::function<void(const std::string& temporary_path)>& write) {
  CheckOutputPath(path, overwrite);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  if (!fs::is_regular_file(tmp, ec)) throw Error(path + ": nothing was written");
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot move the result into place: " + ec.message());
  }
}

void WriteFileAtomically(const std::string& path, bool overwrite, const std::string& bytes) {
  WriteFileAtomically(path, overwrite, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot create " + tmp + ": " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw Error(path + ": write failed: " + std::strerror(errno));
  });
}

}  // namespace eva
