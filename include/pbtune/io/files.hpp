// Input and output files of a command: the one place that decides whether a path may be read
// or written. Loaders read every file through ReadInputFile, which records it; a command then
// hands every path it will write to CheckOutputPaths before it does any work, so that no
// output ever replaces a file the command read, two outputs never share a path, and an
// unwritable folder is found before a long run, not after it.
#pragma once

#include <string>
#include <vector>

namespace pbtune {

// The bytes of a file the command reads.
// Throws InputError "<path>: cannot open file" / "<path>: is a folder, expected a file".
// Records the path (see InputFilesRead).
std::string ReadInputFile(const std::string& path);
// Records `path` as read without reading it (a file opened by other means).
void NoteInputFile(const std::string& path);
// Every file recorded since the start of the process (or the last ForgetInputFiles).
std::vector<std::string> InputFilesRead();
void ForgetInputFiles();

// Drops a leading UTF-8 byte-order mark (EF BB BF) from `text`.
void StripByteOrderMark(std::string& text);

struct OutputPath {
  std::string option;  // how the user gave it: "-o", "--junit", ...
  std::string path;
};

// Throws InputError (one line naming the option and the path) when a path is empty, is a
// folder, resolves (links followed, ".." removed; hard links compared by inode) to a file
// read by this command or to another output, or lies in a folder that cannot be created or
// written.
void CheckOutputPaths(const std::vector<OutputPath>& outputs);

// The name of the temporary file a result is first written to: "<path>.tmp.<pid>", so that
// two runs never share one and a stale one from a killed run is never taken for the result.
std::string TemporaryPath(const std::string& path);

// Writes `content` to `path` atomically: to TemporaryPath(path) in the target's folder (created
// when missing), then renamed, so that an interrupted run leaves nothing half-written; the
// temporary file is removed when the write fails. Throws InputError. It does not compare `path`
// with the files read: a command does that for all its outputs first (CheckOutputPaths).
void WriteFileAtomic(const std::string& path, const std::string& content);

// SHA-256 of a file's bytes, lowercase hex. Throws InputError when unreadable.
std::string Sha256OfFile(const std::string& path);
// SHA-256 of the files' bytes one after the other (`cat a b | sha256sum`), lowercase hex.
std::string Sha256OfFiles(const std::vector<std::string>& paths);

}  // namespace pbtune
