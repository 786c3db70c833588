#include "hcsMshSource.h"

#include <algorithm>
#include <cstring>

namespace hcs
{

bool MshSource::Open(const std::string& path, std::string& error)
{
  this->File_.reset(std::fopen(path.c_str(), "rb"));
  if (!this->File_)
  {
    error = "cannot open the file";
    return false;
  }
  if (std::fseek(this->File_.get(), 0, SEEK_END) != 0)
  {
    error = "cannot determine the file size";
    return false;
  }
  const long size = std::ftell(this->File_.get());
  if (size < 0)
  {
    error = "cannot determine the file size";
    return false;
  }
  this->Size_ = static_cast<std::uint64_t>(size);
  this->Buffer_.resize(1 << 20);
  this->Rewind();
  return true;
}

void MshSource::Rewind()
{
  std::fseek(this->File_.get(), 0, SEEK_SET);
  this->BufferPosition_ = this->BufferLength_ = 0;
  this->Offset_ = 0;
  this->Line_ = 1;
  this->Eof_ = false;
}

int MshSource::Peek()
{
  if (this->BufferPosition_ == this->BufferLength_)
  {
    this->BufferLength_ =
      std::fread(this->Buffer_.data(), 1, this->Buffer_.size(), this->File_.get());
    this->BufferPosition_ = 0;
    if (this->BufferLength_ == 0)
    {
      this->Eof_ = true;
      return EOF;
    }
  }
  return static_cast<unsigned char>(this->Buffer_[this->BufferPosition_]);
}

int MshSource::Get()
{
  const int c = this->Peek();
  if (c != EOF)
  {
    ++this->BufferPosition_;
    ++this->Offset_;
    this->Line_ += c == '\n' ? 1 : 0;
  }
  return c;
}

bool MshSource::GetLine(std::string& line, std::size_t bufferSize)
{
  line.clear();
  while (line.size() + 1 < bufferSize && this->Peek() != EOF)
  {
    // Copy up to the newline, the buffer's end or the line limit, whichever comes first.
    const char* from = this->Buffer_.data() + this->BufferPosition_;
    std::size_t n =
      std::min(this->BufferLength_ - this->BufferPosition_, bufferSize - 1 - line.size());
    const void* newline = std::memchr(from, '\n', n);
    const bool complete = newline != nullptr;
    n = complete ? static_cast<std::size_t>(static_cast<const char*>(newline) - from) + 1 : n;
    line.append(from, n);
    this->BufferPosition_ += n;
    this->Offset_ += n;
    if (complete)
    {
      ++this->Line_;
      break;
    }
  }
  return !line.empty();
}

bool MshSource::Read(void* out, std::size_t bytes)
{
  // Binary data: no line counting (messages in binary files give byte offsets).
  char* target = static_cast<char*>(out);
  while (bytes > 0)
  {
    if (this->Peek() == EOF)
    {
      return false;
    }
    const std::size_t n = std::min(bytes, this->BufferLength_ - this->BufferPosition_);
    std::memcpy(target, this->Buffer_.data() + this->BufferPosition_, n);
    this->BufferPosition_ += n;
    this->Offset_ += n;
    target += n;
    bytes -= n;
  }
  return true;
}

namespace
{
/// isspace() of the C locale, which is what fscanf skips.
inline bool IsSpace(int c)
{
  return c == ' ' || (c >= '\t' && c <= '\r');
}
} // namespace

bool MshSource::Token(std::string& token, long long& line)
{
  token.clear();
  int c = this->Peek();
  while (c != EOF && IsSpace(c))
  {
    this->Get();
    c = this->Peek();
  }
  line = this->Line_;
  while (c != EOF)
  {
    // Take the non-space run of the buffer at once.
    const char* from = this->Buffer_.data() + this->BufferPosition_;
    const char* end = this->Buffer_.data() + this->BufferLength_;
    const char* stop = from;
    while (stop != end && !IsSpace(static_cast<unsigned char>(*stop)))
    {
      ++stop;
    }
    token.append(from, stop);
    this->BufferPosition_ += static_cast<std::size_t>(stop - from);
    this->Offset_ += static_cast<std::uint64_t>(stop - from);
    if (stop != end)
    {
      break;
    }
    c = this->Peek();
  }
  return !token.empty();
}

} // namespace hcs
