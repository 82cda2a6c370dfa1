#pragma once
// Little-endian byte writing and bounds-checked reading for the wire and file formats.
// Reading past the end throws InputError naming what was being read.

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hobos/core/error.h"

namespace hobos {

static_assert(std::endian::native == std::endian::little, "formats assume a little-endian host");

class ByteWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void putMagic(std::string_view magic) {
    for (const char c : magic) put(c);
  }
  void putBytes(std::span<const std::uint8_t> data) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + data.size());
    if (!data.empty()) std::memcpy(bytes_.data() + at, data.data(), data.size());
  }
  [[nodiscard]] std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> data, std::string source)
      : data_(data), source_(std::move(source)) {}

  template <typename T>
  [[nodiscard]] T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T), what).data(), sizeof(T));
    return value;
  }
  [[nodiscard]] std::span<const std::uint8_t> take(std::size_t n, const char* what) {
    if (n > data_.size() - offset_)
      throw InputError(source_ + ": truncated at byte " + std::to_string(offset_) +
                       " while reading " + what);
    auto out = data_.subspan(offset_, n);
    offset_ += n;
    return out;
  }
  [[nodiscard]] std::size_t offset() const { return offset_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - offset_; }
  [[nodiscard]] const std::string& source() const { return source_; }
  // Reads len(magic) bytes and fails with "not a <what> (bad magic)" unless they match.
  void expectMagic(std::string_view magic, const char* what) {
    for (const char expected : magic)
      if (get<char>("magic") != expected) fail(std::string("not a ") + what + " (bad magic)");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + ": " + what + " (at byte " + std::to_string(offset_) + ")");
  }

 private:
  std::span<const std::uint8_t> data_;
  std::size_t offset_ = 0;
  std::string source_;
};

}  // namespace hobos
