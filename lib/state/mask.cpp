#include "state/mask.hpp"

#include <array>

namespace ibr {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

std::string to_base64(const std::string& bytes) {
  std::string out;
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    unsigned v = (unsigned char)bytes[k] << 16 | (unsigned char)bytes[k + 1] << 8 |
                 (unsigned char)bytes[k + 2];
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (k + 1 == bytes.size()) {
    unsigned v = (unsigned char)bytes[k] << 16;
    out += kAlphabet[(v >> 18) & 63], out += kAlphabet[(v >> 12) & 63];
  } else if (k + 2 == bytes.size()) {
    unsigned v = (unsigned char)bytes[k] << 16 | (unsigned char)bytes[k + 1] << 8;
    out += kAlphabet[(v >> 18) & 63], out += kAlphabet[(v >> 12) & 63],
        out += kAlphabet[(v >> 6) & 63];
  }
  return out;
}

Result<std::string> from_base64(const std::string& text, const std::string& what) {
  std::array<int, 256> value;
  value.fill(-1);
  for (int k = 0; k < 64; ++k) value[(unsigned char)kAlphabet[k]] = k;
  if (text.size() % 4 == 1) return fail(what + ": bad base64 length");
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (char ch : text) {
    int v = value[(unsigned char)ch];
    if (v < 0) return fail(what + ": bad base64 character '" + ch + "'");
    acc = (acc << 6) | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((acc >> bits) & 0xff);
    }
  }
  if (acc & ((1u << bits) - 1)) return fail(what + ": bad base64 padding bits");
  return out;
}

std::string encode_mask(const Mask& mask) {
  bool all = true, none = true;
  for (std::uint8_t v : mask) all &= v != 0, none &= v == 0;
  if (all) return "all";
  if (none) return "none";
  std::string varints;
  auto put = [&](std::uint64_t n) {
    do {
      std::uint8_t byte = n & 0x7f;
      n >>= 7;
      varints += char(byte | (n ? 0x80 : 0));
    } while (n);
  };
  bool state = false;
  std::uint64_t run = 0;
  for (std::uint8_t v : mask) {
    if ((v != 0) == state) {
      ++run;
    } else {
      put(run);
      state = !state;
      run = 1;
    }
  }
  put(run);
  return "rle:" + to_base64(varints);
}

Result<Mask> decode_mask(const std::string& text, int width, int height) {
  const std::uint64_t n = std::uint64_t(width) * std::uint64_t(height);
  if (text == "all") return Mask(n, 1);
  if (text == "none") return Mask(n, 0);
  if (text.rfind("rle:", 0) != 0) return fail("mask: expected \"all\", \"none\" or \"rle:...\"");
  IBR_TRY(bytes, from_base64(text.substr(4), "mask"));
  Mask mask;
  mask.reserve(n);
  bool state = false;
  std::uint64_t run = 0;
  int shift = 0;
  std::size_t runs = 0;
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    const std::uint8_t byte = std::uint8_t(bytes[k]);
    if (shift > 56) return fail("mask: run length varint too long");
    run |= std::uint64_t(byte & 0x7f) << shift;
    shift += 7;
    if (byte & 0x80) {
      if (k + 1 == bytes.size()) return fail("mask: truncated run length");
      continue;
    }
    if (run == 0 && runs > 0) return fail("mask: empty run after the first");
    if (byte == 0 && shift > 7) return fail("mask: run length not in its shortest form");
    if (run > n - mask.size()) {
      return fail("mask: runs exceed the image's " + std::to_string(n) + " pixels");
    }
    mask.insert(mask.end(), run, state ? 1 : 0);
    state = !state;
    run = 0;
    shift = 0;
    ++runs;
  }
  if (mask.size() != n) {
    return fail("mask: runs cover " + std::to_string(mask.size()) + " of the image's " +
                std::to_string(n) + " pixels");
  }
  // One text per mask (encode_mask's): every pixel off or on is "none" or "all".
  if (runs == 1 || (runs == 2 && mask[0] != 0)) {
    return fail("mask: every pixel is " + std::string(mask[0] ? "on" : "off") + ": write \"" +
                (mask[0] ? "all" : "none") + "\"");
  }
  return mask;
}

}  // namespace ibr
