// A fork server for the input fuzzer (fuzz_inputs.py --fork-server): hcsmooth's own main(),
// compiled in under another name, run once per mutant in a freshly forked child.
//
// Why: starting hcsmooth costs about 0.2 s of CPU in the dynamic loader and the static
// initializers of VTK, OpenCASCADE and gmsh, ten times what reading a small mutant costs. The
// server pays that once; each child is still a process of its own (a crash, a heap corruption
// found at exit, a hang belong to its mutant alone), with the same code and arguments as an
// hcsmooth process.
//
// Protocol, one line per mutant on stdin: STDERR_FILE TIMEOUT_SECONDS MEMORY_BYTES ARG...
// separated by tabs (the ARGs are hcsmooth's arguments after the program name). The server
// answers one line on stdout: "exit N", "signal N" or "hang" (killed after the timeout).
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

int hcsmoothMain(int argc, char* argv[]);

namespace
{
std::vector<std::string> SplitTabs(const std::string& line)
{
  std::vector<std::string> fields;
  std::istringstream stream(line);
  for (std::string field; std::getline(stream, field, '\t');)
  {
    fields.push_back(field);
  }
  return fields;
}

/// In the child: stdin from /dev/null (the server's own input stays the server's: a child
/// exiting would otherwise move the offset of a seekable stdin it shares), stderr to the file,
/// stdout to /dev/null, the memory limit, then hcsmooth.
[[noreturn]] void RunChild(const std::vector<std::string>& fields)
{
  const int errors = open(fields[0].c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int null = open("/dev/null", O_RDWR);
  if (errors < 0 || null < 0 || dup2(null, 0) < 0 || dup2(errors, 2) < 0 || dup2(null, 1) < 0)
  {
    _exit(120);
  }
  const rlim_t memory = std::strtoull(fields[2].c_str(), nullptr, 10);
  if (memory > 0)
  {
    const rlimit limit{ memory, memory };
    setrlimit(RLIMIT_AS, &limit);
  }
  std::vector<std::string> args(fields.begin() + 3, fields.end());
  args.insert(args.begin(), "hcsmooth");
  std::vector<char*> argv;
  for (std::string& arg : args)
  {
    argv.push_back(arg.data());
  }
  argv.push_back(nullptr);
  // exit(), not _exit(): static destructors and atexit handlers run as in a real hcsmooth
  // process, so a heap corrupted by the reader is found here, in this mutant's child.
  std::exit(hcsmoothMain(static_cast<int>(args.size()), argv.data()));
}

/// Waits for the child at most `timeout` seconds; "exit N", "signal N" or "hang".
std::string Outcome(pid_t child, double timeout)
{
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  int status = 0;
  auto pause = std::chrono::microseconds(200);
  while (waitpid(child, &status, WNOHANG) == 0)
  {
    if (std::chrono::steady_clock::now() > deadline)
    {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      return "hang";
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
  if (WIFSIGNALED(status))
  {
    return "signal " + std::to_string(WTERMSIG(status));
  }
  return "exit " + std::to_string(WEXITSTATUS(status));
}
} // namespace

int main()
{
  for (std::string line; std::getline(std::cin, line);)
  {
    const std::vector<std::string> fields = SplitTabs(line);
    if (fields.size() < 4)
    {
      std::cout << "error: want STDERR_FILE TIMEOUT MEMORY ARG..." << std::endl;
      continue;
    }
    std::cout.flush();
    const pid_t child = fork();
    if (child == 0)
    {
      RunChild(fields);
    }
    std::cout << (child < 0 ? std::string("error: fork failed")
                            : Outcome(child, std::strtod(fields[1].c_str(), nullptr)))
              << std::endl;
  }
  return 0;
}
