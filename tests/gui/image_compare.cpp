// gui_image_compare ACTUAL.png GOLDEN.png TOLERANCE MAX_FRACTION
// Exit 0 if the images have the same size and at most MAX_FRACTION of the pixels differ by more
// than TOLERANCE (0-255) in some channel; prints the figures either way.
#include <cstdio>
#include <cstdlib>

#include "app/gui/image.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s ACTUAL.png GOLDEN.png TOLERANCE MAX_FRACTION\n", argv[0]);
    return 2;
  }
  const auto a = sightline::gui::read_png(argv[1]);
  const auto b = sightline::gui::read_png(argv[2]);
  if (!a || !b) {
    std::fprintf(stderr, "cannot read %s\n", !a ? argv[1] : argv[2]);
    return 2;
  }
  const auto d = sightline::gui::compare_images(*a, *b, std::atoi(argv[3]));
  if (!d.same_size) {
    std::printf("size differs: %dx%d vs %dx%d\n", a->width, a->height, b->width, b->height);
    return 1;
  }
  const double limit = std::atof(argv[4]);
  std::printf("%zu of %zu pixels differ by more than %s (%.4f%%, allowed %.4f%%); max channel difference %d\n",
              d.differing, d.pixels, argv[3], 100 * d.fraction(), 100 * limit, d.max_channel_diff);
  return d.fraction() <= limit ? 0 : 1;
}
