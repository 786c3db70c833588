// Checks on file paths made before any work starts, and atomic writes: a FIFO given as an input
// must not block the process in open(), a bad output path must be reported before a long
// smoothing, and a failed write must leave neither a half file nor a clobbered one.
// Shared by the reader, the smoother filter and hcsmooth (which compiles this file in).
#pragma once

#include <string>

namespace hcs
{

/// Empty when `path` is a regular file this process can read; otherwise what is wrong with it
/// ("does not exist", "is a directory", "is not a regular file (a FIFO, socket or device)",
/// "cannot be opened for reading"). Opens nothing but a regular file.
std::string CheckInputFile(const std::string& path);

/// Empty when a file can be created at `path` (by creating and removing a probe file next to
/// it) and `path` is not a directory or a special file; otherwise what is wrong.
std::string CheckOutputFile(const std::string& path);

/// True when both paths name the same file (the same inode if both exist, else the same
/// normalized absolute path).
bool SameFile(const std::string& a, const std::string& b);

/// A path in the directory of `path` for writing it atomically: write there, then
/// CommitFile(temporary, path).
std::string TemporaryFileFor(const std::string& path);

/// Renames `temporary` over `path` (atomic on POSIX file systems); empty on success, else why.
std::string CommitFile(const std::string& temporary, const std::string& path);

} // namespace hcs
