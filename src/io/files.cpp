#include "pbtune/io/files.hpp"

#include <openssl/evp.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "pbtune/error.hpp"

namespace pbtune {
namespace fs = std::filesystem;

namespace {

// The files read so far. Loaders run on the main thread, but the tuner's threads never load;
// the mutex only keeps the registry sound if that changes.
std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::vector<std::string>& Registry() {
  static std::vector<std::string> files;
  return files;
}

// Absolute, links followed as far as the path exists, "." and ".." removed.
fs::path Resolved(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(path, ec);
  if (ec) return fs::path(path).lexically_normal();
  fs::path canon = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : canon;
}

bool SameFile(const std::string& a, const std::string& b) {
  if (Resolved(a) == Resolved(b)) return true;
  std::error_code ec;
  // Hard links (and bind mounts): the same inode under two names.
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

void StripByteOrderMark(std::string& text) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
}

void NoteInputFile(const std::string& path) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const std::string& p : Registry()) {
    if (p == path) return;
  }
  Registry().push_back(path);
}

std::vector<std::string> InputFilesRead() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  return Registry();
}

void ForgetInputFiles() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().clear();
}

std::string ReadInputFile(const std::string& path) {
  std::error_code ec;
  if (path.empty()) throw InputError("(empty path): expected the path of a file");
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  NoteInputFile(path);
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read failed");
  return buf.str();
}

void CheckOutputPaths(const std::vector<OutputPath>& outputs) {
  const std::vector<std::string> inputs = InputFilesRead();
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputPath& o = outputs[i];
    if (o.path.empty())
      throw InputError(o.option + ": empty path; expected the path of a file to write");
    std::error_code ec;
    if (fs::is_directory(o.path, ec)) {
      throw InputError(o.path + ": " + o.option +
                       " names a folder; expected the path of a file to write");
    }
    for (const std::string& in : inputs) {
      if (SameFile(o.path, in)) {
        throw InputError(o.path + ": " + o.option + " would overwrite " + in +
                         ", a file this command reads; choose another output path");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (SameFile(o.path, outputs[j].path)) {
        throw InputError(o.path + ": " + o.option + " and " + outputs[j].option +
                         " name the same file; give each output its own path");
      }
    }
    // The nearest folder that exists must be a folder we may write in (the rest is created).
    fs::path folder = Resolved(o.path).parent_path();
    while (!folder.empty() && !fs::exists(folder, ec) && folder != folder.parent_path()) {
      folder = folder.parent_path();
    }
    if (!fs::is_directory(folder, ec)) {
      throw InputError(o.path + ": " + o.option + ": " + folder.string() +
                       " is a file, not a folder; cannot create the output there");
    }
    if (::access(folder.c_str(), W_OK | X_OK) != 0) {
      throw InputError(o.path + ": " + o.option + ": cannot write in folder " + folder.string());
    }
  }
}

std::string TemporaryPath(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(path + ": cannot create folder: " + ec.message());
  const std::string tmp = TemporaryPath(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write file");
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename temporary file: " + ec.message());
  }
}

std::string Sha256OfFile(const std::string& path) { return Sha256OfFiles({path}); }

std::string Sha256OfFiles(const std::vector<std::string>& paths) {
  std::string data;
  for (const std::string& path : paths) data += ReadInputFile(path);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(data.data(), data.size(), md, &len, EVP_sha256(), nullptr);
  std::ostringstream hex;
  for (unsigned int i = 0; i < len; ++i)
    hex << std::hex << std::setw(2) << std::setfill('0') << int(md[i]);
  return hex.str();
}

}  // namespace pbtune
