#pragma once
// The bytes of a fuzz input read as a sequence of small decisions (a stand-in for clang's
// FuzzedDataProvider, so that the harnesses also build with GCC for the corpus replay in the ci
// suite). An exhausted input reads as zeros: every decision then takes its first choice, which
// the harnesses make the valid one, so a short input describes a valid file with a few changes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace sph_fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  /// One of n choices (0 .. n-1).
  unsigned pick(unsigned n) { return n == 0 ? 0 : byte() % n; }
  bool flag() { return (byte() & 1) != 0; }
  /// 8 raw bytes as an integer.
  std::uint64_t word() {
    std::uint64_t w = 0;
    for (int k = 0; k < 8; ++k) w = (w << 8) | byte();
    return w;
  }
  /// A double from a table of values that break readers, or any bit pattern.
  double real() {
    static constexpr double table[] = {1.0, 0.0, -1.0, 0.5, 2.0, 3.0, 1e300, -1e300, 1e-300, -0.0, 1.4, 0.1};
    const unsigned k = pick(16);
    if (k < 12) return table[k];
    if (k == 12) return __builtin_nan("");
    if (k == 13) return __builtin_inf();
    if (k == 14) return -__builtin_inf();
    const std::uint64_t w = word();
    double d;
    std::memcpy(&d, &w, sizeof d);
    return d;
  }
  /// A short string of the input's bytes.
  std::string text(std::size_t max_len) {
    const std::size_t len = pick(static_cast<unsigned>(max_len + 1));
    std::string s;
    for (std::size_t k = 0; k < len && remaining() > 0; ++k) s += static_cast<char>(byte());
    return s;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace sph_fuzz
