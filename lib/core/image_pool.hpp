// Images kept for reuse across the frames of a sequence: each frame reads back, merges and
// writes images of the same sizes, and a fresh image is fresh memory, mapped and zeroed by
// the system (core/big_buffer.hpp); a kept one is not. take() hands out a kept image of the
// asked size (its old pixel values in it: the taker writes every pixel) or a new one;
// give() keeps a finished image. Thread-safe: a sequence's frame writer gives back on its own
// thread while the renderer takes on others.
#pragma once

#include <algorithm>
#include <cstddef>
#include <mutex>
#include <vector>

#include "core/image.hpp"

namespace ibr {

class ImagePool {
 public:
  static constexpr std::size_t kKeep = 8;  // images kept at most (the oldest given back first)

  // An image of w x h x c values; every pixel value unspecified.
  Image take(int w, int h, int c) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = std::find_if(kept_.rbegin(), kept_.rend(), [&](const Image& i) {
        return i.width == w && i.height == h && i.channels == c;
      });
      if (it != kept_.rend()) {
        Image img = std::move(*it);
        kept_.erase(std::next(it).base());
        return img;
      }
    }
    return Image(w, h, c);
  }
  // Keeps `img` for a later take() (an empty one is dropped).
  void give(Image&& img) {
    if (img.pixels.empty()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (kept_.size() == kKeep) kept_.erase(kept_.begin());
    kept_.push_back(std::move(img));
    img = Image();
  }

 private:
  std::mutex mutex_;
  std::vector<Image> kept_;  // oldest first
};

}  // namespace ibr
