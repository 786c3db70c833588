#include "hcsFileChecks.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace hcs
{

namespace fs = std::filesystem;

std::string CheckInputFile(const std::string& path)
{
  if (path.empty())
  {
    return "no file name given";
  }
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
  {
    return "does not exist";
  }
  if (fs::is_directory(status))
  {
    return "is a directory";
  }
  if (!fs::is_regular_file(status))
  {
    return "is not a regular file (a FIFO, socket or device)";
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file)
  {
    return std::string("cannot be opened for reading: ") + std::strerror(errno);
  }
  std::fclose(file);
  return {};
}

std::string TemporaryFileFor(const std::string& path)
{
  // Same directory (rename must not cross file systems), hidden, unique within the process.
  static std::atomic<unsigned> counter{ 0 };
  const fs::path target(path);
  const std::string name = "." + target.filename().string() + ".tmp" + std::to_string(::getpid()) +
                           "-" + std::to_string(counter++);
  return (target.parent_path() / name).string();
}

std::string CheckOutputFile(const std::string& path)
{
  if (path.empty())
  {
    return "no file name given";
  }
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && fs::is_directory(status))
  {
    return "is a directory";
  }
  if (fs::exists(status) && !fs::is_regular_file(status))
  {
    return "exists and is not a regular file (a FIFO, socket or device)";
  }
  // The real test: can a file be created in that directory? (Permissions alone do not tell:
  // root, read-only mounts, missing directories.)
  const std::string probe = TemporaryFileFor(path);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
  {
    return std::string("cannot be written: ") + std::strerror(errno);
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return {};
}

bool SameFile(const std::string& a, const std::string& b)
{
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec))
  {
    return fs::equivalent(a, b, ec);
  }
  return fs::weakly_canonical(fs::absolute(a, ec), ec) ==
         fs::weakly_canonical(fs::absolute(b, ec), ec);
}

std::string CommitFile(const std::string& temporary, const std::string& path)
{
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
  {
    const std::string why = std::strerror(errno);
    std::remove(temporary.c_str());
    return why;
  }
  return {};
}

} // namespace hcs
