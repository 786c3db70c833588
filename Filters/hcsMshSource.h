// A byte stream over a .msh file that reads the way libgmsh's MSH readers do (fgets with a
// fixed buffer, fscanf-style tokens, fread), so that the pre-scan (hcsMshPreScan.h) walks the
// file exactly as gmsh will, and can tell the line and the byte offset of what it refuses.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace hcs
{

class MshSource
{
public:
  /// Opens `path` for reading; false with `error` set when it cannot be opened.
  bool Open(const std::string& path, std::string& error);

  std::uint64_t Size() const { return this->Size_; }
  std::uint64_t Offset() const { return this->Offset_; }
  std::uint64_t Remaining() const { return this->Size_ - this->Offset_; }
  /// 1-based number of the line the next byte belongs to (newlines inside binary data read with
  /// Read() are not counted).
  long long Line() const { return this->Line_; }
  /// Sticky end-of-file flag, set by a read that wanted a byte past the end (C's feof).
  bool Eof() const { return this->Eof_; }

  /// fgets(buffer, bufferSize): up to bufferSize - 1 bytes, through the first newline. False
  /// (and `line` empty) when not a single byte was left.
  bool GetLine(std::string& line, std::size_t bufferSize);

  /// fread of exactly `bytes` bytes; false if the file ends first.
  bool Read(void* out, std::size_t bytes);

  /// fscanf-style token: skips white space (isspace), then reads up to the next white space.
  /// False at the end of the file. `line` is the line the token starts on.
  bool Token(std::string& token, long long& line);

  /// Back to the first byte (rewind()).
  void Rewind();

private:
  int Peek();
  int Get();

  struct FileCloser
  {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> File_;
  std::vector<char> Buffer_;
  std::size_t BufferPosition_ = 0;
  std::size_t BufferLength_ = 0;
  std::uint64_t Size_ = 0;
  std::uint64_t Offset_ = 0;
  long long Line_ = 1;
  bool Eof_ = false;
};

} // namespace hcs
